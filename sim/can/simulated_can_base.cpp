#include "intentnav/sim/can/simulated_can_base.h"

#include "intentnav/can/loopback_transport.h"
#include "intentnav/sim/can/simulated_agilex_base.h"
#include "intentnav/sim/can/simulated_cia402_drive.h"

namespace intentnav::can {
namespace {

class AgilexSim : public SimulatedCanBase {
 public:
  AgilexSim(FrameTransport* t, const SimulatedAgilexOptions& o) : base_(t, o) {}
  Status Step(double now, double dt) override { return base_.Step(now, dt); }
  BodyTwist velocity() const override { return base_.velocity(); }
  void SetStalled() override { base_.SetStalled(); }
  Status Set(SimCondition c, bool active) override {
    switch (c) {
      case SimCondition::kRcOverride:
        base_.SetRcOverride(active);
        break;
      case SimCondition::kEstop:
        base_.SetEstop(active);
        break;
      case SimCondition::kFault:
        base_.InjectFault(active ? agilex::kErrMotorDriver : 0);
        break;
      case SimCondition::kPowerCycle:
        base_.PowerCycle();
        break;
    }
    return Status::Ok();
  }

 private:
  SimulatedAgilexBase base_;
};

class MecanumSim : public SimulatedCanBase {
 public:
  MecanumSim(FrameTransport* host_link, const Cia402MecanumOptions& o)
      : host_link_(host_link), opt_(o), kinematics_(o.kinematics) {
    bridge_ = bus_.Connect();
    front_end_ = bus_.Connect();
    rear_end_ = bus_.Connect();
    SimulatedCia402Options f, r;
    f.node_id = o.front_node;
    r.node_id = o.rear_node;
    front_ = std::make_unique<SimulatedCia402Drive>(front_end_.get(), f);
    rear_ = std::make_unique<SimulatedCia402Drive>(rear_end_.get(), r);
  }
  Status Step(double now, double dt) override {
    Status first;
    frames_.clear();
    if (Status s = host_link_->Receive(&frames_); !s.ok()) first = s;
    for (const CanFrame& f : frames_) {
      if (Status s = bridge_->Send(f); !s.ok() && first.ok()) first = s;
    }
    for (SimulatedCia402Drive* d : {front_.get(), rear_.get()}) {
      if (Status s = d->Step(now, dt); !s.ok() && first.ok()) first = s;
    }
    frames_.clear();
    if (Status s = bridge_->Receive(&frames_); !s.ok() && first.ok()) first = s;
    for (const CanFrame& f : frames_) {
      if (Status s = host_link_->Send(f); !s.ok() && first.ok()) first = s;
    }
    return first;
  }
  BodyTwist velocity() const override {
    // wheel_velocity takes the 0-based channel index (sub-index 1 -> 0).
    const std::array<double, 4> w{
        front_->wheel_velocity(opt_.front_left_channel - 1) / opt_.gear_ratio,
        front_->wheel_velocity(opt_.front_right_channel - 1) / opt_.gear_ratio,
        rear_->wheel_velocity(opt_.rear_left_channel - 1) / opt_.gear_ratio,
        rear_->wheel_velocity(opt_.rear_right_channel - 1) / opt_.gear_ratio};
    BodyTwist t;
    (void)kinematics_.Forward(w, &t);  // geometry validated with the config
    return t;
  }
  Status Set(SimCondition c, bool active) override {
    switch (c) {
      case SimCondition::kFault:
        if (active) front_->InjectFault(0x2310);  // CiA 402: continuous over-current
        return Status::Ok();
      case SimCondition::kPowerCycle:
        front_->PowerCycle();
        rear_->PowerCycle();
        return Status::Ok();
      default:
        return Status(StatusCode::kInvalidArgument,
                      "CiA 402 drives have no remote control or chassis e-stop input");
    }
  }

 private:
  FrameTransport* host_link_;
  Cia402MecanumOptions opt_;
  MecanumKinematics kinematics_;
  LoopbackBus bus_;
  std::unique_ptr<FrameTransport> bridge_, front_end_, rear_end_;
  std::unique_ptr<SimulatedCia402Drive> front_, rear_;
  std::vector<CanFrame> frames_;
};

}  // namespace

Status SimulatedCanBase::Create(const BaseConfig& config, FrameTransport* transport,
                                std::unique_ptr<SimulatedCanBase>* out) {
  if (transport == nullptr || out == nullptr)
    return Status(StatusCode::kNullArgument, "simulated base: transport or out is NULL");
  if (config.protocol == "agilex") {
    SimulatedAgilexOptions o;
    if (config.agilex.odometry_track_width > 0.0)
      o.track_width = config.agilex.odometry_track_width;
    if (!config.agilex.omni) o.max_lateral = 0.0;
    *out = std::make_unique<AgilexSim>(transport, o);
    return Status::Ok();
  }
  if (config.protocol == "cia402") {
    INTENTNAV_RETURN_IF_ERROR(MecanumKinematics(config.cia402.kinematics).Validate());
    *out = std::make_unique<MecanumSim>(transport, config.cia402);
    return Status::Ok();
  }
  return Status(StatusCode::kInvalidArgument,
                "simulated base: protocol '" + config.protocol + "' is not agilex or cia402");
}

}  // namespace intentnav::can
