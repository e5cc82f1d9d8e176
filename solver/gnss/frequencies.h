#pragma once
// Carrier frequencies (Hz) canyon's GNSS models refer to: the ionosphere scales with 1/f^2 from the
// frequency a broadcast model is defined at.
namespace canyon {

constexpr double kFrequencyL1 = 1575.42e6;    // GPS L1, Galileo E1, BeiDou B1C
constexpr double kFrequencyB1I = 1561.098e6;  // BeiDou B1I, the reference of the BeiDou Klobuchar model
constexpr double kFrequencyB3I = 1268.52e6;   // BeiDou B3I

}  // namespace canyon
