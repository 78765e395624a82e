// REFERENCE DATA: the numbers the paper publishes, hard-coded here and
// nowhere else. Karfakis, Couceiro, Portugal, "NR5G-SAM: A SLAM Framework
// for Field Robot Applications Based on 5G New Radio", Sensors 23 (2023),
// sec. 5: Table 1 (FR1, 3.5 GHz, 60 kHz SCS) and Table 2 (FR2, 29.5 GHz,
// 240 kHz SCS), "RMSE ± standard deviation (in meters)", prior and post
// LIO-SAM failure (../shared/paper/nr5g-sam-paper.txt lines 337-341, 371-375).
//
// The tables are copied as printed. The prose of sec. 5 disagrees with them
// in places (FR2 post NR5G-SAM "± 0.16" vs 0.19 in Table 2; FR2 post LIO-SAM
// "53.61 ± 107.49" vs Table 2's 52.87 ± 106.84, which repeats Table 1's
// value); we keep the tables. The paper gives no EKF, RSSI or bound rows.
#pragma once

#include <array>
#include <string_view>

namespace nr5g::eval::paper {

struct Cell {
  double rmse_m;
  double std_m;
};

struct Row {  // one estimator: prior, post
  std::string_view method;
  Cell prior;
  Cell post;
};

struct Table {
  std::string_view id;     // "Table 1"
  std::string_view setup;  // "FR1"
  std::string_view caption;
  std::array<Row, 3> rows;  // 5G Positioning, NR5G-SAM, LIO-SAM
};

inline constexpr Table kTable1{"Table 1",
                               "FR1",
                               "FR1 (3.5 GHz, 60 kHz SCS), paper sec. 5",
                               {{{"5G Positioning", {0.90, 0.66}, {0.91, 0.65}},
                                 {"NR5G-SAM", {0.55, 0.47}, {0.52, 0.46}},
                                 {"LIO-SAM", {0.12, 0.26}, {52.87, 106.84}}}}};

inline constexpr Table kTable2{"Table 2",
                               "FR2",
                               "FR2 (29.5 GHz, 240 kHz SCS), paper sec. 5",
                               {{{"5G Positioning", {0.22, 0.16}, {0.22, 0.16}},
                                 {"NR5G-SAM", {0.23, 0.22}, {0.19, 0.19}},
                                 {"LIO-SAM", {0.12, 0.26}, {52.87, 106.84}}}}};

/// The paper's table for a scenario: the FR is read from the name
/// (paper_fr1, field_fr2, ...); nullptr when the name has neither.
inline const Table* table_for_scenario(std::string_view scenario) {
  if (scenario.find("fr1") != std::string_view::npos) return &kTable1;
  if (scenario.find("fr2") != std::string_view::npos) return &kTable2;
  return nullptr;
}

}  // namespace nr5g::eval::paper
