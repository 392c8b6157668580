#include "video/gst_handles.hpp"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cmath>

namespace lapsurgie::devices::video::detail {

std::string framerate_fraction(double fps) {
  int numerator = 0;
  int denominator = 1;
  gst_util_double_to_fraction(fps, &numerator, &denominator);
  return std::to_string(numerator) + "/" + std::to_string(denominator);
}

std::string describe_bus_message(GstMessage* message) {
  const char* source = GST_MESSAGE_SRC_NAME(message) != nullptr ? GST_MESSAGE_SRC_NAME(message) : "?";
  if (GST_MESSAGE_TYPE(message) == GST_MESSAGE_EOS) {
    return std::string("end of stream from '") + source + "'";
  }
  GError* error = nullptr;
  gchar* debug = nullptr;
  if (GST_MESSAGE_TYPE(message) == GST_MESSAGE_ERROR) {
    gst_message_parse_error(message, &error, &debug);
  } else if (GST_MESSAGE_TYPE(message) == GST_MESSAGE_WARNING) {
    gst_message_parse_warning(message, &error, &debug);
  } else {
    return std::string(GST_MESSAGE_TYPE_NAME(message)) + " from '" + source + "'";
  }
  std::string text = std::string("element '") + source + "': " + (error != nullptr ? error->message : "error");
  if (debug != nullptr) text += std::string(" (") + debug + ")";
  if (error != nullptr) g_error_free(error);
  g_free(debug);
  return text;
}

ElementPtr find_by_factory(GstBin* bin, const char* factory) {
  GstIterator* iterator = gst_bin_iterate_recurse(bin);
  GValue item = G_VALUE_INIT;
  ElementPtr found;
  bool done = false;
  while (!done) {
    switch (gst_iterator_next(iterator, &item)) {
      case GST_ITERATOR_OK: {
        auto* element = GST_ELEMENT(g_value_get_object(&item));
        GstElementFactory* made_by = gst_element_get_factory(element);
        if (made_by != nullptr && g_strcmp0(GST_OBJECT_NAME(made_by), factory) == 0) {
          found.reset(GST_ELEMENT(gst_object_ref(element)));
          done = true;
        }
        g_value_reset(&item);
        break;
      }
      case GST_ITERATOR_RESYNC:
        gst_iterator_resync(iterator);
        break;
      default:
        done = true;
        break;
    }
  }
  g_value_unset(&item);
  gst_iterator_free(iterator);
  return found;
}

ElementPtr parse_pipeline(const std::string& description, std::string& error) {
  GError* parse_error = nullptr;
  // FATAL_ERRORS: a description with an unknown element is an error, not a
  // pipeline with a hole in it.
  GstElement* element = gst_parse_launch_full(description.c_str(), nullptr, GST_PARSE_FLAG_FATAL_ERRORS,
                                              &parse_error);
  if (parse_error != nullptr) {
    error = std::string("pipeline \"") + description + "\": " + parse_error->message;
    g_error_free(parse_error);
    if (element != nullptr) gst_object_unref(element);
    return {};
  }
  if (element == nullptr) {
    error = std::string("pipeline \"") + description + "\": could not be built";
    return {};
  }
  // A one-element description is not a bin; the sources expect a pipeline.
  if (!GST_IS_PIPELINE(element)) {
    GstElement* pipeline = gst_pipeline_new(nullptr);
    gst_bin_add(GST_BIN(pipeline), element);
    element = pipeline;
  }
  return ElementPtr(GST_ELEMENT(gst_object_ref_sink(element)));
}

namespace {

GstBusSyncReply lower_priority_on_enter(GstBus* /*bus*/, GstMessage* message, gpointer /*data*/) {
  if (GST_MESSAGE_TYPE(message) == GST_MESSAGE_STREAM_STATUS) {
    GstStreamStatusType type{};
    GstElement* owner = nullptr;
    gst_message_parse_stream_status(message, &type, &owner);
    // ENTER is posted by the new streaming thread itself, before it runs.
    if (type == GST_STREAM_STATUS_TYPE_ENTER) {
      ::setpriority(PRIO_PROCESS, static_cast<id_t>(::syscall(SYS_gettid)), kVideoThreadNice);
    }
  }
  return GST_BUS_PASS;
}

}  // namespace

void lower_streaming_thread_priority(GstElement* pipeline) {
  const BusPtr bus(gst_element_get_bus(pipeline));
  gst_bus_set_sync_handler(bus.get(), lower_priority_on_enter, nullptr, nullptr);
}

}  // namespace lapsurgie::devices::video::detail
