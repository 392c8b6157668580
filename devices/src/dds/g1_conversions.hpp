#pragma once
// Between the generated unitree_hg types and the plain robot::g1 values:
// every field copied both ways, bit for bit; no validation and no CRC
// change (the caller seals and checks, docs/g1.md "Wire format").

#include "lapsurgie/robot/g1_low_level.hpp"
#include "unitree_hg/msg/LowCmd_.h"
#include "unitree_hg/msg/LowState_.h"

namespace lapsurgie::devices::dds {

unitree_hg::msg::dds_::LowCmd_ to_dds(const robot::g1::LowCmd& command);
robot::g1::LowCmd from_dds(const unitree_hg::msg::dds_::LowCmd_& msg);

unitree_hg::msg::dds_::LowState_ to_dds(const robot::g1::LowState& state);
robot::g1::LowState from_dds(const unitree_hg::msg::dds_::LowState_& msg);

}  // namespace lapsurgie::devices::dds
