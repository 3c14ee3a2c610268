// A secure robot (evoloop-base and evoloop-slam with --secure) refuses every participant that
// may not command it: one without security, one whose certificate's permissions do not allow
// publishing (the monitor role), one from another CA, and one with the project's identity but
// permissions it signed itself. None of them moves the robot or starts an evaluation. The
// positive controls: the episode role's cmd_vel moves it, the coordinator's request starts an
// evaluation. What the test sees of the robot it sees as a secure observer (the monitor role).
// Run inside a private network namespace by ctest.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <vector>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>

#include "evoloop_msgsPubSubTypes.h"
#include "geometry_msgsPubSubTypes.h"
#include "nav_msgsPubSubTypes.h"
#include "participants/common/errors.h"
#include "participants/common/options.h"
#include "participants/common/participant.h"
#include "participants/common/qos.h"
#include "participants/common/reader.h"
#include "participants/common/security.h"
#include "participants/common/topic_names.h"
#include "participants/common/writer.h"
#include "tests/support/process.h"

namespace evoloop {
namespace {

namespace em = evoloop_msgs::msg;
namespace fdds = eprosima::fastdds::dds;
using evoloop::testing::Process;
using std::chrono::milliseconds;
using Odometry = nav_msgs::msg::Odometry;

// Secure discovery needs a handshake per pair of participants: more than plain discovery.
constexpr milliseconds kSecureDiscoveryTimeout{60000};
// How long an intruder keeps trying. A plain or secure participant allowed to command the robot
// matches it within a second or two here (the positive controls show it matches at all).
constexpr milliseconds kAttackTime{5000};

void Run(const std::string& command) { ASSERT_EQ(std::system(command.c_str()), 0) << command; }

// Two certificate sets (the project's and another CA's), and permissions for the project's
// monitor identity that allow everything, signed by the other CA: made once for all tests.
class Certificates {
 public:
  Certificates() {
    const std::string make = std::string(EVOLOOP_SOURCE_DIR) + "/launch_scripts/make-certs";
    root_ = ::testing::TempDir() + "/secure_robot_certs";
    Run("rm -rf '" + root_ + "' && mkdir -p '" + root_ + "'");
    Run(make + " --out '" + project() + "' >/dev/null");
    Run(make + " --out '" + other() + "' >/dev/null");
    std::ifstream in(other() + "/monitor/permissions.xml");
    std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string allow_all = "<publish><topics><topic>*</topic></topics></publish>";
    xml.replace(xml.find("<subscribe>"), 0, allow_all);
    std::ofstream(root_ + "/forged.xml") << xml;
    Run("openssl smime -sign -text -in '" + root_ + "/forged.xml' -out '" + forged() +
        "' -signer '" + other() + "/ca.cert.pem' -inkey '" + other() + "/private/ca.key.pem'");
  }
  std::string project() const { return root_ + "/project"; }
  std::string other() const { return root_ + "/other"; }
  std::string forged() const { return root_ + "/forged.p7s"; }

 private:
  std::string root_;
};

dds::ParticipantOptions Options(const std::string& name, const std::string& dir,
                                const std::string& role) {
  dds::DdsFlags flags;
  flags.secure_dir = dir;
  flags.secure_role = role;
  return dds::ResolveParticipantOptions(flags, name);
}

// Everything the test sees of the robot, recorded as it arrives.
class RobotObserver {
 public:
  explicit RobotObserver(dds::Participant& p)
      : truth_(p, EVOLOOP_TOPIC_GROUND_TRUTH, dds::QosPreset::kSensorStream,
               {[this](const Odometry& m, const dds::WriterId&) {
                  std::lock_guard<std::mutex> lock(mutex_);
                  if (m.twist().twist().angular().z() != 0.0 ||
                      m.twist().twist().linear().x() != 0.0) {
                    ++moving_samples_;
                  }
                  last_truth_ = m;
                  ++truth_samples_;
                },
                {}}),
        status_(p, EVOLOOP_TOPIC_ROBOT_STATUS, dds::QosPreset::kLatestState,
                {[this](const em::RobotStatus& s, const dds::WriterId&) {
                   std::lock_guard<std::mutex> lock(mutex_);
                   if (s.state() == em::ROBOT_BUSY) busy_with_.insert(s.evaluation_id());
                   ++status_samples_;
                 },
                 {}}),
        result_reader_(p, EVOLOOP_TOPIC_EVALUATION_RESULT, dds::QosPreset::kDurableResult,
                       {[this](const em::EvaluationResult& r, const dds::WriterId&) {
                          std::lock_guard<std::mutex> lock(mutex_);
                          results_.insert(r.evaluation_id());
                        },
                        {}}),
        episode_reader_(p, EVOLOOP_TOPIC_EPISODE_STATUS, dds::QosPreset::kLatestState,
                        {[this](const em::EpisodeStatus& s, const dds::WriterId&) {
                           std::lock_guard<std::mutex> lock(mutex_);
                           episodes_.insert(s.episode_id());
                         },
                         {}}) {}

  // Waits until the base's true pose and the SLAM's robot status arrive.
  bool WaitForRobot(milliseconds timeout) {
    return WaitFor(timeout, [this] { return truth_samples_ > 0 && status_samples_ > 0; });
  }
  bool WaitForMotion(milliseconds timeout) {
    return WaitFor(timeout, [this] { return moving_samples_ > 0; });
  }
  bool WaitForStandstill(milliseconds timeout) {
    return WaitFor(timeout, [this] {
      return last_truth_ && last_truth_->twist().twist().angular().z() == 0.0 &&
             last_truth_->twist().twist().linear().x() == 0.0;
    });
  }
  bool WaitForBusy(const std::string& evaluation, milliseconds timeout) {
    return WaitFor(timeout, [&] { return busy_with_.count(evaluation) > 0; });
  }

  int moving_samples() {
    std::lock_guard<std::mutex> lock(mutex_);
    return moving_samples_;
  }
  // Whether the robot took anything of the evaluation or episode of this id.
  bool Heard(const std::string& id) {
    std::lock_guard<std::mutex> lock(mutex_);
    return busy_with_.count(id) > 0 || results_.count(id) > 0 || episodes_.count(id) > 0;
  }

 private:
  template <class Condition>
  bool WaitFor(milliseconds timeout, Condition condition) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (condition()) return true;
      }
      std::this_thread::sleep_for(milliseconds(20));
    }
    return false;
  }

  std::mutex mutex_;
  int truth_samples_ = 0, status_samples_ = 0, moving_samples_ = 0;
  std::optional<Odometry> last_truth_;
  std::set<std::string> busy_with_, results_, episodes_;
  dds::Reader<nav_msgs::msg::OdometryPubSubType> truth_;
  dds::Reader<em::RobotStatusPubSubType> status_;
  dds::Reader<em::EvaluationResultPubSubType> result_reader_;
  dds::Reader<em::EpisodeStatusPubSubType> episode_reader_;
};

em::EvaluationRequest Request(const std::string& id) {
  em::EvaluationRequest r;
  r.run_id("security");
  r.evaluation_id(id);
  r.attempt(1);
  r.target_robot("r1");
  const double curve[18] = {0.1,     0.36,     0.3,     0.16,    0.062,   0.0151,
                            0.00255, 0.000324, 2.5e-05, 1.3e-06, 4.8e-08, 1.2e-09,
                            1.9e-11, 2.2e-13,  1.7e-15, 8.5e-18, 2.9e-20, 6.9e-23};
  for (int i = 0; i < 18; ++i) r.prediction_lc()[i] = curve[i];
  r.plan().turns(1);
  r.plan().angular_speed(1.0);
  r.timeout(120);
  return r;
}

em::EpisodeCommand Episode(const std::string& id) {
  em::EpisodeCommand c;
  c.robot_id("r1");
  c.episode_id(id);
  c.commander("intruder");
  c.kind(em::EPISODE_START);
  c.plan().turns(1);
  c.plan().angular_speed(1.0);
  return c;
}

geometry_msgs::msg::Twist Turn() {
  geometry_msgs::msg::Twist t;
  t.angular().z(1.0);
  return t;
}

// A participant that tries everything that moves the robot or starts an evaluation: cmd_vel,
// an episode command and an evaluation request. Built on Fast DDS directly, so that it can carry
// any security properties, also ones evoloop's own checks would refuse. A writer its own
// permissions forbid is not created (Fast DDS refuses it locally).
class Intruder {
 public:
  Intruder(const std::string& name, const fdds::DomainParticipantQos& qos) {
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    dds::DdsFlags flags;
    participant_ = factory->create_participant(
        static_cast<fdds::DomainId_t>(dds::ResolveParticipantOptions(flags, name).domain_id), qos);
    if (participant_ == nullptr) throw dds::Error("cannot create participant " + name);
    publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    cmd_vel_ = MakeWriter(EVOLOOP_TOPIC_CMD_VEL, new geometry_msgs::msg::TwistPubSubType());
    episode_ = MakeWriter(EVOLOOP_TOPIC_EPISODE_COMMAND, new em::EpisodeCommandPubSubType());
    request_ = MakeWriter(EVOLOOP_TOPIC_EVALUATION_REQUEST, new em::EvaluationRequestPubSubType());
  }
  ~Intruder() {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }

  int writers_created() const {
    return (cmd_vel_ != nullptr) + (episode_ != nullptr) + (request_ != nullptr);
  }

  // Sends all three at 10 Hz for the given time; returns the readers any writer matched.
  int Attack(const std::string& id, milliseconds duration) {
    auto twist = Turn();
    auto episode = Episode(id);
    auto request = Request(id);
    const auto end = std::chrono::steady_clock::now() + duration;
    while (std::chrono::steady_clock::now() < end) {
      if (cmd_vel_) cmd_vel_->write(&twist);
      if (episode_) episode_->write(&episode);
      if (request_) request_->write(&request);
      std::this_thread::sleep_for(milliseconds(100));
    }
    int matched = 0;
    for (fdds::DataWriter* w : {cmd_vel_, episode_, request_}) {
      fdds::PublicationMatchedStatus status;
      if (w != nullptr && w->get_publication_matched_status(status) == ReturnCode_t::RETCODE_OK) {
        matched += status.current_count;
      }
    }
    return matched;
  }

 private:
  fdds::DataWriter* MakeWriter(const std::string& name, fdds::TopicDataType* type) {
    fdds::TypeSupport support(type);
    support.register_type(participant_);
    fdds::Topic* topic =
        participant_->create_topic(name, support.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    if (topic == nullptr) return nullptr;
    return publisher_->create_datawriter(topic, dds::WriterQos(dds::QosPreset::kCommand));
  }

  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::DataWriter* cmd_vel_ = nullptr;
  fdds::DataWriter* episode_ = nullptr;
  fdds::DataWriter* request_ = nullptr;
};

fdds::DomainParticipantQos SecureQos(const dds::SecurityFiles& files) {
  fdds::DomainParticipantQos qos;
  dds::AddSecurityProperties(files, qos);
  return qos;
}

dds::SecurityFiles Files(const std::string& dir, const std::string& role) {
  return dds::SecurityFilesFor({dir, role});
}

class SecureRobotTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { certs_ = new Certificates(); }
  static void TearDownTestSuite() { delete certs_; }
  static Certificates* certs_;
};
Certificates* SecureRobotTest::certs_ = nullptr;

TEST_F(SecureRobotTest, OnlyPermittedParticipantsMoveTheRobotOrStartEvaluations) {
  const std::string certs = certs_->project();
  Process base("evoloop-base", {"--robot-id", "r1", "--secure", certs, "--log-level", "warn"});
  Process slam("evoloop-slam",
               {"--robot-id", "r1", "--backend", "sim", "--secure", certs, "--log-level", "error"});
  dds::Participant observer_participant(Options("observer", certs, "monitor"));
  RobotObserver robot(observer_participant);
  ASSERT_TRUE(robot.WaitForRobot(kSecureDiscoveryTimeout))
      << "a secure observer sees the secure robot";

  struct Case {
    std::string name;
    fdds::DomainParticipantQos qos;
    int writers_it_may_create;  // what its own permissions allow locally
  };
  std::vector<Case> cases;
  cases.push_back({"no-security", fdds::DomainParticipantQos(), 3});
  // A certificate of this CA whose permissions do not allow publishing at all.
  cases.push_back({"monitor-role", SecureQos(Files(certs, "monitor")), 0});
  // Another CA's operator and coordinator: allowed there, strangers here.
  cases.push_back({"other-ca-episode", SecureQos(Files(certs_->other(), "episode")), 2});
  cases.push_back({"other-ca-ga", SecureQos(Files(certs_->other(), "ga")), 1});
  // This CA's monitor identity with permissions to publish anything that it signed itself.
  dds::SecurityFiles forged = Files(certs, "monitor");
  forged.permissions = certs_->forged();
  fdds::DomainParticipantQos forged_qos;
  dds::AddSecurityProperties(forged, forged_qos);
  for (auto& p : forged_qos.properties().properties()) {
    if (p.name() == "dds.sec.access.builtin.Access-Permissions.permissions_ca") {
      p.value() = "file://" + certs_->other() + "/ca.cert.pem";
    } else if (p.name() == "dds.sec.access.builtin.Access-Permissions.governance") {
      p.value() = "file://" + certs_->other() + "/governance.p7s";
    }
  }
  cases.push_back({"forged-permissions", forged_qos, 3});

  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    Intruder intruder(c.name, c.qos);
    EXPECT_EQ(intruder.writers_created(), c.writers_it_may_create);
    EXPECT_EQ(intruder.Attack(c.name, kAttackTime), 0) << "no robot reader matches it";
    EXPECT_EQ(robot.moving_samples(), 0) << "the robot does not move";
    EXPECT_FALSE(robot.Heard(c.name)) << "no evaluation or episode starts";
  }

  // Positive control 1: the episode role's cmd_vel moves the robot.
  {
    dds::Participant p(Options("operator", certs, "episode"));
    dds::Writer<geometry_msgs::msg::TwistPubSubType> cmd_vel(p, EVOLOOP_TOPIC_CMD_VEL,
                                                             dds::QosPreset::kCommand);
    ASSERT_TRUE(cmd_vel.WaitForReaders(1, kSecureDiscoveryTimeout));
    bool moved = false;
    for (int i = 0; i < 300 && !moved; ++i) {
      cmd_vel.Write(Turn());
      moved = robot.WaitForMotion(milliseconds(100));
    }
    EXPECT_TRUE(moved) << "an allowed cmd_vel moves the robot";
  }
  ASSERT_TRUE(robot.WaitForStandstill(milliseconds(10000))) << "the watchdog stops it";

  // Positive control 2: the coordinator's request starts an evaluation.
  dds::Participant p(Options("coordinator", certs, "ga"));
  dds::Writer<em::EvaluationRequestPubSubType> requests(p, EVOLOOP_TOPIC_EVALUATION_REQUEST,
                                                        dds::QosPreset::kCommand);
  ASSERT_TRUE(requests.WaitForReaders(1, kSecureDiscoveryTimeout));
  bool busy = false;
  for (int i = 0; i < 60 && !busy; ++i) {
    requests.Write(Request("allowed"));
    busy = robot.WaitForBusy("allowed", milliseconds(1000));
  }
  EXPECT_TRUE(busy) << "the coordinator's request starts an evaluation";
  EXPECT_TRUE(robot.WaitForMotion(milliseconds(30000))) << "and the base runs its episode";
}

// A participant from outside the secure set: an unsecured coordinator sees no robot at all.
TEST_F(SecureRobotTest, AnUnsecuredParticipantSeesNothingOfASecureRobot) {
  const std::string certs = certs_->project();
  Process base("evoloop-base", {"--robot-id", "r1", "--secure", certs, "--log-level", "warn"});
  dds::Participant secure(Options("observer", certs, "monitor"));
  RobotObserver seen(secure);
  dds::Participant plain(dds::ResolveParticipantOptions({}, "plain-observer"));
  std::atomic<int> plain_samples{0};
  dds::Reader<nav_msgs::msg::OdometryPubSubType> truth(
      plain, EVOLOOP_TOPIC_GROUND_TRUTH, dds::QosPreset::kSensorStream,
      {[&](const Odometry&, const dds::WriterId&) { ++plain_samples; }, {}});
  ASSERT_TRUE(seen.WaitForStandstill(kSecureDiscoveryTimeout))
      << "the secure observer gets the base's true pose";
  std::this_thread::sleep_for(kAttackTime);
  EXPECT_EQ(truth.MatchedWriters(), 0);
  EXPECT_EQ(plain_samples.load(), 0);
}

}  // namespace
}  // namespace evoloop
