#include "review_frame.hpp"

#include <QPainter>
#include <algorithm>
#include <cstring>

#include "lapsurgie/devices/video/recorded_video.hpp"
#include "lapsurgie/video/sbs_layout.hpp"

namespace lapsurgie::ui::review {

namespace {

QImage to_qimage(const devices::video::DecodedImage& decoded) {
  // BGRx bytes are QImage::Format_RGB32's layout on a little-endian machine.
  QImage image(decoded.width, decoded.height, QImage::Format_RGB32);
  const auto row_bytes = static_cast<std::size_t>(decoded.width) * 4;
  for (int y = 0; y < decoded.height; ++y) {
    std::memcpy(image.scanLine(y), decoded.bgrx.data() + static_cast<std::size_t>(y) * decoded.stride, row_bytes);
  }
  return image;
}

}  // namespace

RecordedFrames::RecordedFrames(std::filesystem::path directory, VideoOpener open)
    : directory_(std::move(directory)), open_(std::move(open)) {}

Expected<QImage> RecordedFrames::decode(const devices::recording::RecordedVideoFrame& frame) {
  auto found = files_.find(frame.file);
  if (found == files_.end()) {
    File file;
    if (!open_) {
      file.error = frame.file + ": no video reader in this build";
    } else if (auto opened = open_(directory_ / frame.file)) {
      file.video = std::move(opened).value();
    } else {
      file.error = opened.error().message;
    }
    found = files_.emplace(frame.file, std::move(file)).first;
  }
  if (!found->second.video) return Error{found->second.error};
  auto decoded = found->second.video->frame_at(frame.pts_ns);
  if (!decoded) {
    return Error{frame.file + ": frame at " + std::to_string(frame.pts_ns) + " ns: " + decoded.error().message};
  }
  const auto& image = decoded.value();
  if (image.width <= 0 || image.height <= 0 || image.stride < image.width * 4 ||
      image.bgrx.size() < static_cast<std::size_t>(image.stride) * static_cast<std::size_t>(image.height)) {
    return Error{frame.file + ": frame at " + std::to_string(frame.pts_ns) + " ns: image of inconsistent size"};
  }
  return to_qimage(image);
}

QImage compose_review_frame(const QImage& image, QSize size, const video::HudState& state,
                            const video::HudVideo& video, const QFont& font, QStringList* texts) {
  QImage canvas = image.isNull() ? QImage(size, QImage::Format_RGB32) : image.convertToFormat(QImage::Format_RGB32);
  if (image.isNull()) canvas.fill(Qt::black);
  const int width = canvas.width();
  const auto layout = lapsurgie::video::sbs_layout(lapsurgie::video::SbsMode::full, width / 2, canvas.height(), width,
                                                   canvas.height());
  const auto eyes = video::hud_layouts(layout, lapsurgie::video::SbsMode::full, 0, state, video, font);
  QPainter painter(&canvas);
  for (const auto& eye : eyes) video::paint_hud_layout(painter, eye);
  if (texts) {
    texts->clear();
    for (const auto& item : eyes[0].items) *texts << item.text;
  }
  return canvas;
}

FrameView::FrameView(QWidget* parent) : QWidget(parent) {
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
  setMinimumSize(240, 90);
}

void FrameView::set_image(QImage image) {
  image_ = std::move(image);
  update();
}

QSize FrameView::sizeHint() const { return {640, 240}; }

int FrameView::heightForWidth(int width) const {
  if (image_.isNull() || image_.width() == 0) return width * 3 / 8;
  return width * image_.height() / image_.width();
}

void FrameView::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.fillRect(rect(), Qt::black);
  if (image_.isNull()) return;
  const QSize scaled = image_.size().scaled(size(), Qt::KeepAspectRatio);
  const QRect target(QPoint((width() - scaled.width()) / 2, (height() - scaled.height()) / 2), scaled);
  painter.setRenderHint(QPainter::SmoothPixmapTransform);
  painter.drawImage(target, image_);
}

}  // namespace lapsurgie::ui::review
