#pragma once
// The review's picture (docs/recording.md "Review"): the recorded frame at a
// time decoded from its file (each file opened once, through the opener the
// application gives: RecordedVideo::open, or a test's fake), with the HUD
// drawn over both eyes as the surgeon's window drew it (hud.hpp), and the
// widget that shows it scaled to fit.

#include <QImage>
#include <QString>
#include <QStringList>
#include <QWidget>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "lapsurgie/ui/review/review_window.hpp"
#include "lapsurgie/ui/video/hud.hpp"

namespace lapsurgie::ui::review {

/// Decodes recorded frames, keeping one RecordedVideo per file.
class RecordedFrames {
 public:
  RecordedFrames(std::filesystem::path directory, VideoOpener open);
  /// The frame (side by side) of `frame`; an error names the file and why.
  Expected<QImage> decode(const devices::recording::RecordedVideoFrame& frame);

 private:
  std::filesystem::path directory_;
  VideoOpener open_;
  struct File {
    std::unique_ptr<devices::video::RecordedVideo> video;
    std::string error;  ///< why it did not open (not retried)
  };
  std::map<std::string, File> files_;
};

/// `image` (side by side; null: black of `size`) with the HUD in both eyes.
/// `texts` receives the left eye's HUD texts, in drawing order.
QImage compose_review_frame(const QImage& image, QSize size, const video::HudState& state,
                            const video::HudVideo& video, const QFont& font, QStringList* texts);

/// Shows an image scaled to fit, centred, at its aspect ratio.
class FrameView : public QWidget {
  Q_OBJECT

 public:
  explicit FrameView(QWidget* parent = nullptr);
  void set_image(QImage image);
  [[nodiscard]] const QImage& image() const { return image_; }
  [[nodiscard]] QSize sizeHint() const override;
  [[nodiscard]] bool hasHeightForWidth() const override { return true; }
  [[nodiscard]] int heightForWidth(int width) const override;

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  QImage image_;
};

}  // namespace lapsurgie::ui::review
