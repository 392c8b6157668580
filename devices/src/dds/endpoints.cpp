#include "endpoints.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>

namespace lapsurgie::devices::dds {
namespace fdds = eprosima::fastdds::dds;

Endpoints::Endpoints(std::shared_ptr<SharedParticipant> participant)
    : participant_(std::move(participant)) {}

Expected<fdds::DataWriter*> Endpoints::add_writer(fdds::Topic* topic, const fdds::DataWriterQos& qos,
                                                  fdds::DataWriterListener* listener) {
  topics_.push_back(topic);  // released by close() whatever happens next
  if (publisher_ == nullptr) {
    publisher_ = participant_->get()->create_publisher(fdds::PUBLISHER_QOS_DEFAULT, nullptr,
                                                       fdds::StatusMask::none());
    if (publisher_ == nullptr) return Error{"cannot create a DDS publisher"};
  }
  fdds::DataWriter* writer = publisher_->create_datawriter(
      topic, qos, listener,
      listener != nullptr ? fdds::StatusMask::publication_matched() : fdds::StatusMask::none());
  if (writer == nullptr) return Error{"cannot create a DDS writer on " + topic->get_name()};
  writers_.push_back(writer);
  return writer;
}

Expected<fdds::DataReader*> Endpoints::add_reader(fdds::Topic* topic, const fdds::DataReaderQos& qos,
                                                  fdds::DataReaderListener* listener) {
  topics_.push_back(topic);
  if (subscriber_ == nullptr) {
    subscriber_ = participant_->get()->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT, nullptr,
                                                         fdds::StatusMask::none());
    if (subscriber_ == nullptr) return Error{"cannot create a DDS subscriber"};
  }
  // Only what the listeners handle: data_on_readers stays off so that Fast
  // DDS calls on_data_available on the reader's listener.
  fdds::StatusMask mask = fdds::StatusMask::none();
  mask << fdds::StatusMask::data_available() << fdds::StatusMask::subscription_matched()
       << fdds::StatusMask::requested_deadline_missed() << fdds::StatusMask::liveliness_changed();
  fdds::DataReader* reader = subscriber_->create_datareader(
      topic, qos, listener, listener != nullptr ? mask : fdds::StatusMask::none());
  if (reader == nullptr) return Error{"cannot create a DDS reader on " + topic->get_name()};
  readers_.push_back(reader);
  return reader;
}

void Endpoints::close() {
  if (!participant_) return;
  // 1. No user callback after this line (waits for those running).
  gate_.close();
  // 2. Detach the listeners, then delete readers before writers (a reader
  //    is what calls back), then the publisher and subscriber.
  for (fdds::DataReader* reader : readers_) reader->set_listener(nullptr);
  for (fdds::DataWriter* writer : writers_) writer->set_listener(nullptr);
  for (fdds::DataReader* reader : readers_) subscriber_->delete_datareader(reader);
  for (fdds::DataWriter* writer : writers_) publisher_->delete_datawriter(writer);
  readers_.clear();
  writers_.clear();
  fdds::DomainParticipant* participant = participant_->get();
  if (subscriber_ != nullptr) participant->delete_subscriber(subscriber_);
  if (publisher_ != nullptr) participant->delete_publisher(publisher_);
  subscriber_ = nullptr;
  publisher_ = nullptr;
  // 3. Topics, then (if last) the participant.
  for (fdds::Topic* topic : topics_) participant_->release_topic(topic);
  topics_.clear();
  participant_.reset();
}

}  // namespace lapsurgie::devices::dds
