#pragma once
// TopicTraits<T>: for each generated wire type T (canyon_v1_*), its topic descriptor, topic name
// and QoS preset. Topic<T>, Writer<T>, Reader<T> and OwnedSample<T> read them, so that a type
// always travels on one topic with one QoS.
#include "idl/canyon.h"
#include "idl/qos.h"
#include "idl/topics.h"

namespace canyon {

template <class T>
struct TopicTraits;  // defined below for every topic type; anything else does not compile

#define CANYON_WIRE_TOPIC(Type, topic_name, qos_profile)                             \
  template <>                                                                       \
  struct TopicTraits<Type> {                                                        \
    static const dds_topic_descriptor_t* descriptor() { return &Type##_desc; }      \
    static constexpr const char* name = topic_name;                                 \
    static constexpr QosProfile profile = qos_profile;                              \
  };

CANYON_WIRE_TOPIC(canyon_v1_ImuSample, topics::kImu, QosProfile::Sensor)
CANYON_WIRE_TOPIC(canyon_v1_PseudorangeEpoch, topics::kPseudorangeEpoch, QosProfile::Sensor)
CANYON_WIRE_TOPIC(canyon_v1_PositionFix, topics::kPositionFix, QosProfile::Sensor)
CANYON_WIRE_TOPIC(canyon_v1_OdometrySample, topics::kOdometry, QosProfile::Sensor)
CANYON_WIRE_TOPIC(canyon_v1_Estimate, topics::kEstimate, QosProfile::Stream)
CANYON_WIRE_TOPIC(canyon_v1_SmoothedWindow, topics::kSmoothedWindow, QosProfile::Snapshot)
CANYON_WIRE_TOPIC(canyon_v1_FinalState, topics::kFinalState, QosProfile::Stream)
CANYON_WIRE_TOPIC(canyon_v1_Residuals, topics::kResiduals, QosProfile::Stream)
CANYON_WIRE_TOPIC(canyon_v1_Status, topics::kStatus, QosProfile::Status)
CANYON_WIRE_TOPIC(canyon_v1_Diagnostic, topics::kDiagnostic, QosProfile::Stream)
CANYON_WIRE_TOPIC(canyon_v1_EpochAck, topics::kEpochAck, QosProfile::Control)
CANYON_WIRE_TOPIC(canyon_v1_ControlRequest, topics::kControlRequest, QosProfile::Control)
CANYON_WIRE_TOPIC(canyon_v1_ControlReply, topics::kControlReply, QosProfile::Control)

#undef CANYON_WIRE_TOPIC

}  // namespace canyon
