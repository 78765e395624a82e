// EpochAssembler, the receiver's side of the glue the services and the
// batch runner share: the observations of one epoch gathered across gNBs,
// incomplete epochs handed out, late ones set aside. The emulator's side
// (epoch scheduling, the per-epoch bound): tests/gnb_emulator.
#include <gtest/gtest.h>

#include "nr5g/ue_receiver/epoch_assembler.hpp"
#include "radio_test_util.hpp"

using nr5g::radio::test::obs;
using nr5g::ue_receiver::EpochAssembler;

TEST(EpochAssembler, CompletesWhenAllGnbsReported) {
  EpochAssembler a(3);
  EXPECT_TRUE(a.add(obs(1, 0)).epochs.empty());
  EXPECT_TRUE(a.add(obs(2, 0)).epochs.empty());
  const auto out = a.add(obs(3, 0));
  ASSERT_EQ(out.epochs.size(), 1u);
  EXPECT_EQ(out.epochs[0].size(), 3u);
}

TEST(EpochAssembler, AnEpochFarEnoughBehindIsHandedOutIncomplete) {
  EpochAssembler a(5, 2);
  a.add(obs(1, 7));
  a.add(obs(2, 7));
  EXPECT_TRUE(a.add(obs(1, 8)).epochs.empty()) << "one epoch newer: 7 may still complete";
  const auto out = a.add(obs(1, 9));
  ASSERT_EQ(out.epochs.size(), 1u);
  EXPECT_EQ(out.epochs[0].size(), 2u);
  EXPECT_EQ(out.epochs[0][0].epoch_index, 7);
  const auto rest = a.flush();
  ASSERT_EQ(rest.epochs.size(), 2u);
  EXPECT_EQ(rest.epochs[0][0].epoch_index, 8);
  EXPECT_EQ(rest.epochs[1][0].epoch_index, 9);
}

// DDS orders samples per gNB (instance), not across gNBs: a later epoch's
// sample may overtake; the epoch still completes.
TEST(EpochAssembler, ToleratesReorderingAcrossGnbs) {
  EpochAssembler a(3, 2);
  a.add(obs(1, 4));
  EXPECT_TRUE(a.add(obs(1, 5)).epochs.empty());
  a.add(obs(2, 4));
  const auto out = a.add(obs(3, 4));
  ASSERT_EQ(out.epochs.size(), 1u);
  EXPECT_EQ(out.epochs[0].size(), 3u);
  a.add(obs(2, 5));
  const auto out5 = a.add(obs(3, 5));
  ASSERT_EQ(out5.epochs.size(), 1u);
  EXPECT_EQ(out5.epochs[0].size(), 3u);
}

TEST(EpochAssembler, CompletingAnEpochHandsOutOlderPartialOnesFirst) {
  EpochAssembler a(2, 5);
  a.add(obs(1, 1));
  a.add(obs(1, 2));
  const auto out = a.add(obs(2, 2));
  ASSERT_EQ(out.epochs.size(), 2u);
  EXPECT_EQ(out.epochs[0][0].epoch_index, 1);
  EXPECT_EQ(out.epochs[1].size(), 2u);
  EXPECT_EQ(a.add(obs(2, 1)).late.size(), 1u);
}

TEST(EpochAssembler, LateObservationsAreSetAside) {
  EpochAssembler a(2);
  a.add(obs(1, 3));
  a.add(obs(2, 3));  // epoch 3 complete
  const auto late = a.add(obs(2, 3));
  EXPECT_TRUE(late.epochs.empty());
  EXPECT_EQ(late.late.size(), 1u);
  EXPECT_EQ(a.add(obs(1, 2)).late.size(), 1u);
}

// The source's progress closes an epoch a gNB in outage never completes,
// without waiting for newer epochs; what comes for it afterwards is late.
TEST(EpochAssembler, TheSourcesProgressClosesPartialEpochs) {
  EpochAssembler a(3, 4);
  a.add(obs(1, 10));
  a.add(obs(2, 10));
  a.add(obs(1, 11));
  EXPECT_FALSE(a.close_through(9).epochs.size()) << "nothing at or before 9";
  const auto out = a.close_through(10);
  ASSERT_EQ(out.epochs.size(), 1u);
  EXPECT_EQ(out.epochs[0].size(), 2u);
  EXPECT_EQ(out.epochs[0][0].epoch_index, 10);
  EXPECT_TRUE(a.pending()) << "epoch 11 still being assembled";
  EXPECT_EQ(a.add(obs(3, 10)).late.size(), 1u);
  // An epoch the source closed with nothing heard at all: its observations are late too.
  a.close_through(13);
  EXPECT_FALSE(a.pending());
  EXPECT_EQ(a.add(obs(1, 12)).late.size(), 1u);
  EXPECT_TRUE(a.add(obs(1, 14)).late.empty());
}
