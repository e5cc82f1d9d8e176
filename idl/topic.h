#pragma once
// Topic<T>: the DDS topic that wire type T travels on (name and descriptor from TopicTraits<T>),
// owned RAII. Writer<T> and Reader<T> create their own; use this directly only for other names.
#include <dds/dds.h>

#include <string>

#include "idl/dds_error.h"
#include "idl/entity.h"
#include "idl/participant.h"
#include "idl/qos.h"
#include "idl/topic_traits.h"

namespace canyon {

// The QoS every Writer<T> and Reader<T> creates its topic with. Cyclone refuses a second local
// topic of the same name with a different QoS, so the topic keeps its preset's defaults whatever
// options its readers and writers use (their own QoS is what governs delivery).
template <class T>
Qos topicQos() {
  return Qos::forProfile(TopicTraits<T>::profile);
}

template <class T>
class Topic {
 public:
  Topic(const Participant& participant, const Qos& qos, const char* name = TopicTraits<T>::name)
      : name_(name),
        entity_(checkDds(dds_create_topic(participant.handle(), TopicTraits<T>::descriptor(), name,
                                          qos.get(), nullptr),
                         "dds_create_topic(" + name_ + ")")) {}

  dds_entity_t handle() const { return entity_.get(); }
  const std::string& name() const { return name_; }

 private:
  std::string name_;
  Entity entity_;
};

}  // namespace canyon
