#pragma once
// The exception boundary between Qt and the session. An exception must
// never leave a Qt event handler (Qt's event loop is not exception-safe: it
// would terminate the console, or leave the window half updated while the
// instruments move). Every handler that calls into the session runs its
// work through guarded_call: what is thrown is caught here, told to the
// loop (both arms latch internal_error and nothing new is published until
// the operator acknowledges) and handed back as text for the window.

#include <QString>
#include <functional>
#include <optional>

#include "lapsurgie/devices/console_control.hpp"

namespace lapsurgie::ui {

/// Runs `action`; nullopt when it returned normally, else "<what>: <the
/// exception's message>" after reporting it to `control`. Never throws.
std::optional<QString> guarded_call(devices::ConsoleControl& control, const char* what,
                                    const std::function<void()>& action) noexcept;

}  // namespace lapsurgie::ui
