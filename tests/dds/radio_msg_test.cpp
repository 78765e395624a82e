// radio_msg's conversion of ue_receiver's measurements to nr5g/ue_measurements
// and back, through the CDR the topic carries: every field of
// radio::GnbMeasurement survives (the NLoS evidence appended at the end of
// the @final GnbMeasurement included; NaN where the receiver has none).
#include <cmath>
#include <cstring>
#include <limits>

#include <gtest/gtest.h>

#include "nr5g/radio_msg/convert.hpp"
#include "nr5g_msgPubSubTypes.h"

namespace {
bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
}  // namespace

TEST(RadioMsg, MeasurementEpochSurvivesTheWire) {
  nr5g::radio::MeasurementEpoch e;
  e.stamp_ns = 1'234'000'000;
  e.epoch = 31;
  nr5g::radio::GnbMeasurement a;
  a.gnb_id = 3;
  a.range_m = 1012.25;
  a.range_sigma_m = 0.3;
  a.rssi_dbm = -81.5;
  a.snr_db = 33.0;
  a.range_crlb_m = 0.02;
  a.flags = nr5g::radio::kMeasValid | nr5g::radio::kMeasRangeValid | nr5g::radio::kMeasNlos;
  a.first_path_rel_db = -4.5;
  a.strongest_delay_s = 17e-9;
  a.rms_delay_spread_s = 41e-9;
  a.cir_kurtosis = 12.5;
  a.nlos_score = 0.93;
  nr5g::radio::GnbMeasurement b;  // a low-SNR range: no evidence
  b.gnb_id = 5;
  b.flags = nr5g::radio::kMeasLowSnr;
  b.reject_reason = 7;
  e.gnbs = {a, b};

  nr5g::msg::UeMeasurements m, back;
  nr5g::radio_msg::to_msg(e, 2, m);
  nr5g::msg::UeMeasurementsPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&m)());
  ASSERT_TRUE(type.serialize(&m, &payload));
  ASSERT_TRUE(type.deserialize(&payload, &back));
  EXPECT_EQ(back.robot_id(), 2u);
  const nr5g::radio::MeasurementEpoch r = nr5g::radio_msg::from_msg(back);
  EXPECT_EQ(r.stamp_ns, e.stamp_ns);
  EXPECT_EQ(r.epoch, e.epoch);
  ASSERT_EQ(r.gnbs.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const auto &x = e.gnbs[i], &y = r.gnbs[i];
    EXPECT_EQ(x.gnb_id, y.gnb_id);
    EXPECT_EQ(x.flags, y.flags);
    EXPECT_EQ(x.reject_reason, y.reject_reason);
    for (const auto& [u, v] : {std::pair{x.range_m, y.range_m},
                               {x.range_sigma_m, y.range_sigma_m},
                               {x.rssi_dbm, y.rssi_dbm},
                               {x.snr_db, y.snr_db},
                               {x.range_crlb_m, y.range_crlb_m},
                               {x.first_path_rel_db, y.first_path_rel_db},
                               {x.strongest_delay_s, y.strongest_delay_s},
                               {x.rms_delay_spread_s, y.rms_delay_spread_s},
                               {x.cir_kurtosis, y.cir_kurtosis},
                               {x.nlos_score, y.nlos_score}})
      EXPECT_TRUE(same(u, v)) << i << ": " << u << " vs " << v;
  }
  EXPECT_TRUE(std::isnan(r.gnbs[1].nlos_score));
}
