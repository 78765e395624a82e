// Bitwise comparison of two radio::GnbMeasurement (NaN equals NaN: the same
// computation, not a close one), field by field, for the tests that require
// a measurement to survive unchanged (the wire, the knowledge boundary).
#pragma once

#include <cstring>
#include <string>
#include <tuple>

#include <gtest/gtest.h>

#include "nr5g/radio/measurements.hpp"

namespace nr5g::radio::test {

inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// EXPECTs every field of `a` and `b` bit-identical; `where` names the pair.
inline void expect_same_bits(const GnbMeasurement& a, const GnbMeasurement& b, const std::string& where) {
  EXPECT_EQ(a.gnb_id, b.gnb_id) << where;
  EXPECT_EQ(a.flags, b.flags) << where;
  EXPECT_EQ(a.reject_reason, b.reject_reason) << where;
  for (const auto& [name, x, y] : {std::tuple{"range_m", a.range_m, b.range_m},
                                   {"range_sigma_m", a.range_sigma_m, b.range_sigma_m},
                                   {"rssi_dbm", a.rssi_dbm, b.rssi_dbm},
                                   {"snr_db", a.snr_db, b.snr_db},
                                   {"range_crlb_m", a.range_crlb_m, b.range_crlb_m},
                                   {"first_path_rel_db", a.first_path_rel_db, b.first_path_rel_db},
                                   {"strongest_delay_s", a.strongest_delay_s, b.strongest_delay_s},
                                   {"rms_delay_spread_s", a.rms_delay_spread_s, b.rms_delay_spread_s},
                                   {"cir_kurtosis", a.cir_kurtosis, b.cir_kurtosis},
                                   {"nlos_score", a.nlos_score, b.nlos_score},
                                   {"pru_correction_m", a.pru_correction_m, b.pru_correction_m}})
    EXPECT_TRUE(same_bits(x, y)) << where << " " << name << ": " << x << " vs " << y;
}

}  // namespace nr5g::radio::test
