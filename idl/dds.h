#pragma once
// canyon's C++ layer over the Cyclone DDS C API, in one include: Participant, Topic<T>,
// Writer<T>, Reader<T> (+ SampleBatch<T>), OwnedSample<T>, QoS presets, DdsError, the bundled
// loopback config (ensureDdsConfig) and the generated wire types (idl/canyon.h).
// Typical use:
//   std::cout << canyon::ensureDdsConfig() << "\n";
//   canyon::Participant participant(domain);
//   canyon::Writer<canyon_v1_ImuSample> writer(participant);
//   writer.waitForMatch(std::chrono::seconds(5));
//   writer.write(canyon::toWire(imu, "car1", seq++));   // idl/conversions/measurements.h
//   writer.waitForAcks(std::chrono::seconds(5));
#include "idl/canyon.h"
#include "idl/dds_config.h"
#include "idl/dds_error.h"
#include "idl/entity.h"
#include "idl/owned_sample.h"
#include "idl/participant.h"
#include "idl/qos.h"
#include "idl/reader.h"
#include "idl/sample_batch.h"
#include "idl/topic.h"
#include "idl/topic_traits.h"
#include "idl/topics.h"
#include "idl/wait_set.h"
#include "idl/writer.h"
