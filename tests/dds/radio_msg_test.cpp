// radio_msg's conversion of ue_receiver's measurements to nr5g/ue_measurements
// and back, through the CDR the topic carries: every field of
// radio::GnbMeasurement survives (the NLoS evidence appended at the end of
// the @final GnbMeasurement included; NaN where the receiver has none).
#include <cmath>
#include <cstring>
#include <limits>

#include <gtest/gtest.h>

#include "measurement_compare.hpp"
#include "nr5g/radio_msg/convert.hpp"
#include "nr5g_msgPubSubTypes.h"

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
    nr5g::radio::test::expect_same_bits(e.gnbs[i], r.gnbs[i], "gNB " + std::to_string(i));
  }
  EXPECT_TRUE(std::isnan(r.gnbs[1].nlos_score));
}
