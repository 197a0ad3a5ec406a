// The frame proposer and its baselines (estimators/sonar/proposer, association): hand-made score
// streams with the proposals worked out by hand.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "estimators/sonar/association.hpp"
#include "estimators/sonar/proposer.hpp"
#include "tests/estimators/sonar_asfm_scene.hpp"

namespace sb::est {
namespace {

using Frames = std::vector<std::size_t>;
using Times = std::vector<double>;

std::vector<double> stamps(std::size_t n, double step_s) {
  std::vector<double> s(n);
  for (std::size_t i = 0; i < n; ++i) s[i] = step_s * static_cast<double>(i);
  return s;
}

std::function<double(std::size_t)> takes(double seconds) {
  return [seconds](std::size_t) { return seconds; };
}

TEST(EstimatorsSonarProposer, ProposesEveryFrameAtOrAboveTheThreshold) {
  // 1 s apart, no motion condition, an operator who needs 0.5 s: each frame with score >= 0.99
  // (0.99 itself included) is proposed as it arrives.
  const std::vector<double> scores = {0.5, 0.995, 0.98, 0.999, 0.99, 0.2, 0.991, 0.9899};
  ProposerOptions o;
  o.t_motion_s = 0.0;
  o.n_thresh = 10;
  const ProposalRun run = run_proposer(stamps(scores.size(), 1.0), scores, o, takes(0.5));
  EXPECT_EQ(run.proposed, (Frames{1, 3, 4, 6}));
  EXPECT_EQ(run.proposed_at_s, (Times{1.0, 3.0, 4.0, 6.0}));
  EXPECT_EQ(run.annotated_at_s, (Times{1.5, 3.5, 4.5, 6.5}));
  EXPECT_EQ(run.finished_at_s, 7.0);  // the stream ran out (last stamp 7 s) before 10 frames
}

TEST(EstimatorsSonarProposer, MotionThresholdSpacesProposals) {
  // Every frame informative, 0.5 s apart, an instant operator: T_motion = 2 s allows one
  // proposal every 2 s; N_thresh = 3 stops after frames at 0, 2 and 4 s.
  const std::vector<double> scores(20, 1.0);
  ProposerOptions o;
  o.n_thresh = 3;
  const ProposalRun run = run_proposer(stamps(20, 0.5), scores, o, takes(0.0));
  EXPECT_EQ(run.proposed, (Frames{0, 4, 8}));
  EXPECT_EQ(run.proposed_at_s, (Times{0.0, 2.0, 4.0}));
  EXPECT_EQ(run.finished_at_s, 4.0);
}

TEST(EstimatorsSonarProposer, BusyOperatorGetsTheBestCandidateAndTheSetIsCleared) {
  // 1 s apart, T_motion = 2 s, 3.5 s per annotation, N_thresh = 3.
  //  t = 0: frame 0 proposed; busy until 3.5. Frame 1 (t = 1) is too soon after the proposal;
  //         frames 2 (0.999) and 3 (0.993) are candidates.
  //  t = 3.5: the best, frame 2, is proposed; the set is cleared (frame 3 is never proposed).
  //  Busy until 7.0. Frames 4 (1.0) and 5 (0.999) are within 2 s of 3.5: not candidates;
  //  frame 6 (0.991) is. Frame 7 (0.995) arrives at 7.0, when the annotation ends: it joins the
  //  candidates first and wins. Its annotation ends at 10.5, the third: done.
  const std::vector<double> scores = {0.995, 0.999, 0.999, 0.993, 1.0, 0.999,
                                      0.991, 0.995, 1.0,   1.0,   1.0, 1.0};
  ProposerOptions o;
  o.n_thresh = 3;
  const ProposalRun run = run_proposer(stamps(scores.size(), 1.0), scores, o, takes(3.5));
  EXPECT_EQ(run.proposed, (Frames{0, 2, 7}));
  EXPECT_EQ(run.proposed_at_s, (Times{0.0, 3.5, 7.0}));
  EXPECT_EQ(run.annotated_at_s, (Times{3.5, 7.0, 10.5}));
  EXPECT_EQ(run.finished_at_s, 10.5);
  // Candidates as they arrived: 0, then 2, 3 (1 too soon), 6, 7 (4, 5 too soon after 3.5), then
  // 9 and 10 (2 s and more after 7.0), left when the third annotation ends at 10.5.
  EXPECT_EQ(run.candidates, (Frames{0, 2, 3, 6, 7, 9, 10}));
}

TEST(EstimatorsSonarProposer, NoProposalAfterTheStreamEnds) {
  // Frames 0-4, all informative, 2.5 s per annotation: frame 0 at 0; at 2.5 the earliest of
  // the equal candidates 1 and 2; frames 3 and 4 wait, but the stream ends at 4 s. The last
  // annotation still finishes at 5 s.
  ProposerOptions o;
  o.t_motion_s = 0.0;
  const ProposalRun run = run_proposer(stamps(5, 1.0), std::vector<double>(5, 1.0), o, takes(2.5));
  EXPECT_EQ(run.proposed, (Frames{0, 1}));
  EXPECT_EQ(run.proposed_at_s, (Times{0.0, 2.5}));
  EXPECT_EQ(run.annotated_at_s, (Times{2.5, 5.0}));
  EXPECT_EQ(run.finished_at_s, 5.0);
}

TEST(EstimatorsSonarProposer, OnlineClassStateAndErrors) {
  ProposerOptions o;
  o.n_thresh = 1;
  FrameProposer p(o);
  p.offer(0, 0.0, 0.5);
  EXPECT_EQ(p.candidate_count(), 0u);
  EXPECT_FALSE(p.propose_if_free(0.0).has_value());
  p.offer(1, 0.1, 0.995);
  EXPECT_THROW(p.annotated(0.1), std::logic_error);  // nothing proposed yet
  EXPECT_EQ(p.propose_if_free(0.1), std::optional<std::size_t>(1));
  EXPECT_TRUE(p.operator_busy());
  EXPECT_EQ(p.last_proposal_s(), 0.1);
  p.offer(2, 5.0, 0.999);
  EXPECT_FALSE(p.propose_if_free(5.0).has_value());  // busy
  p.annotated(5.0);
  EXPECT_TRUE(p.done());
  EXPECT_FALSE(p.propose_if_free(5.0).has_value());           // done: N_thresh = 1
  EXPECT_THROW(p.offer(3, 4.0, 1.0), std::invalid_argument);  // stamps went back
  p.offer(4, 9.0, 1.0);
  EXPECT_EQ(p.candidate_count(), 0u);  // done: offers are ignored

  ProposerOptions bad;
  bad.n_thresh = 0;
  EXPECT_THROW(FrameProposer{bad}, std::invalid_argument);
  EXPECT_THROW(run_proposer({0.0, 1.0}, {1.0}, {}, takes(1.0)), std::invalid_argument);
  EXPECT_THROW(run_proposer({0.0}, {1.0}, {}, takes(-1.0)), std::invalid_argument);
}

TEST(EstimatorsSonarProposer, Baselines) {
  EXPECT_EQ(naive_subsample(400, 5), (Frames{0, 80, 160, 240, 320}));
  EXPECT_EQ(naive_subsample(10, 3), (Frames{0, 3, 6}));
  EXPECT_EQ(naive_subsample(4, 4), (Frames{0, 1, 2, 3}));
  EXPECT_TRUE(naive_subsample(4, 0).empty());
  EXPECT_THROW(naive_subsample(4, 5), std::invalid_argument);
  EXPECT_EQ(every_frame(3), (Frames{0, 1, 2}));
  EXPECT_EQ(every_informative_frame({0.99, 0.5, 1.0, 0.98999}, 0.99), (Frames{0, 2}));
}

// --- Association baseline -------------------------------------------------------------------

// A 40-frame, 90 deg orbit around the box with noisy clicks and navigation.
test::AsfmScene association_scene() {
  RandomStream rng(11);
  test::AsfmSceneOptions o;
  o.frames = 40;
  o.arc_rad = geom::deg2rad(90.0);
  o.heave_m = 1.0;
  o.nav_step_sigma_m = 0.005;
  o.nav_step_sigma_rad = geom::deg2rad(0.05);
  o.range_sigma_m = 0.01;
  o.bearing_sigma_rad = geom::deg2rad(0.2);
  return test::make_asfm_scene(o, rng);
}

// Feature 2 clicked at the echo of landmark 3 (1 m away on the box).
AsfmFrame misclicked(const test::AsfmScene& scene, std::size_t i) {
  AsfmFrame f = scene.frames[i];
  for (auto& c : f.clicks) {
    if (c.feature == 2) {
      const auto& wrong = f.clicks[3];
      c.range_m = wrong.range_m;
      c.bearing_rad = wrong.bearing_rad;
    }
  }
  return f;
}

TEST(EstimatorsSonarAssociation, RejectsAMisclickedFeatureAndTooFewClicks) {
  const auto scene = association_scene();
  const std::vector<AsfmFrame> kept = {scene.frames[0]};
  EXPECT_TRUE(clicks_associate({}, scene.frames[0]));
  EXPECT_TRUE(clicks_associate(kept, scene.frames[5]));
  EXPECT_TRUE(clicks_associate(kept, scene.frames[30]));
  EXPECT_FALSE(clicks_associate(kept, misclicked(scene, 5)));
  EXPECT_FALSE(clicks_associate(kept, misclicked(scene, 30)));
  // Two clicks are not enough (rule 1); three unseen landmarks associate with nothing (rule 2).
  AsfmFrame two = scene.frames[5];
  two.clicks.resize(2);
  EXPECT_FALSE(clicks_associate(kept, two));
  AsfmFrame unseen = scene.frames[5];
  for (auto& c : unseen.clicks) c.feature += 10;
  EXPECT_FALSE(clicks_associate(kept, unseen));
  AssociationOptions bad;
  bad.gate_sigmas = 0.0;
  EXPECT_THROW(clicks_associate(kept, scene.frames[5], bad), std::invalid_argument);
}

TEST(EstimatorsSonarAssociation, RandomProposalsAreSeededAndKeepOnlyConsistentFrames) {
  const auto scene = association_scene();
  // Frames divisible by 3 are not informative: the operator clicks two features only; frames
  // with i % 3 == 1 are mis-clicked; the rest are good.
  auto annotate = [&](std::size_t i) {
    if (i % 3 == 0) {
      AsfmFrame f = scene.frames[i];
      f.clicks.resize(2);
      return f;
    }
    return i % 3 == 1 ? misclicked(scene, i) : scene.frames[i];
  };
  AssociationOptions o;
  o.frames_needed = 4;
  RandomStream a(21), b(21), c(22);
  const AssociationRun ra = run_association_baseline(40, annotate, o, a);
  const AssociationRun rb = run_association_baseline(40, annotate, o, b);
  const AssociationRun rc = run_association_baseline(40, annotate, o, c);
  EXPECT_EQ(ra.proposed, rb.proposed);
  EXPECT_EQ(ra.kept, rb.kept);
  EXPECT_NE(ra.proposed, rc.proposed);
  for (const AssociationRun* r : {&ra, &rc}) {
    EXPECT_TRUE(r->reached);
    ASSERT_EQ(r->kept.size(), 4u);
    EXPECT_GT(r->proposed.size(), r->kept.size());
    // The first kept frame fixes which kind of frame associates: once it is a good one, every
    // kept frame is good, and no two-click frame is ever kept.
    for (std::size_t k : r->kept) {
      EXPECT_NE(k % 3, 0u) << k;
      EXPECT_EQ(k % 3, r->kept.front() % 3) << k;
    }
  }
  // Without frames_needed, eq. 5.2 for the 6 kept landmarks: 2 frames.
  RandomStream d(21);
  EXPECT_EQ(run_association_baseline(40, annotate, {}, d).kept.size(), 2u);
}

}  // namespace
}  // namespace sb::est
