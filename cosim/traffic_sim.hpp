#pragma once
// TrafficSim: the one interface between ecodrive and a traffic simulation.
//
// Three implementations:
//  - LibsumoSim (libsumo_sim.hpp): SUMO embedded in this process through libsumo (the default; fastest, no
//    sockets).
//  - TraciSim (traci_sim.hpp): SUMO in another process, through libtraci over TCP, either a server the user
//    started (`sumo -c X.sumocfg --remote-port P`, we connect to host:P) or one we launch ourselves.
//  - ScriptedTrafficSim (scripted_sim.hpp): pure C++, no SUMO: a straight road, fixed-time signals and an
//    optional leader, for unit tests and for the controllers' tests.
//
// Nothing in this header includes SUMO: libsumo and libtraci share one header set whose namespace is chosen
// by the LIBTRACI macro (LIBSUMO_NAMESPACE in libsumo/TraCIDefs.h), so each implementation lives in its own
// translation unit with its own defines, and callers only see these plain types.
//
// Conventions: SI units (m, s, m/s, m/s^2); times are SUMO simulation times in seconds; "distance" is the
// ego's coordinate along its route in metres from the start of the route's first edge, internal junction
// lanes included (see route_geometry.hpp); grades are rise/run (0.02 = 2 %), not degrees.
//
// Errors: every implementation turns SUMO's errors into the two types below, with the sim time and the
// vehicle or object id in the message. SimError is recoverable (libsumo::TraCIException: a bad id, a
// vehicle that is not there yet); SimFatalError is not (libsumo::FatalTraCIError, a lost connection, SUMO
// quitting): the caller stops the run, keeps what it wrote, and marks it incomplete.
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace eco::cosim {

// A recoverable error from the traffic simulation (SUMO's TraCIException).
class SimError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An unrecoverable one (SUMO's FatalTraCIError, connection lost, simulation ended): stop the run.
class SimFatalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// How to start (or reach) the simulation.
struct SimStartSpec {
  std::string sumocfg_path;             // -c FILE; required for LibsumoSim and for a TraciSim we launch
  std::vector<std::string> extra_args;  // after ours; an option of the same name replaces ours (sumo_args.hpp)
  int seed = 42;                        // --seed; runs are deterministic for a given seed
  double step_length_s = 0.1;           // --step-length; <= 0 keeps the config's value
  // TraciSim only: connect to a running `sumo --remote-port port` on host when port > 0; otherwise
  // launch `sumo_binary` ourselves with the arguments above.
  std::string host = "localhost";
  int port = 0;
  int connect_retries = 10;  // one try per second
  double read_timeout_s = 60.0;  // TraciSim to a port: the handshake and every later read or write wait no longer
  std::string sumo_binary = "sumo";
};

// SUMO's speed mode bits (TraCI "speed mode", vehicle.setSpeedMode): which of SUMO's checks still apply to
// a speed set by TraCI. Bit 0 safe speed, 1 max acceleration (the vType's accel), 2 max deceleration,
// 3 right of way at unsignalized junctions, 4 brake at red lights.
//  - kSpeedModeDefault (31, normal mode): all on; SUMO's safe speed wins over the command. Note that for
//    an EIDM vehicle (the corridors' ego) the "safe speed" also holds IDM's approach to the speed limit
//    (a (1 - (v / v0)^4)), so a command close to the limit is trimmed a little (measured: 14.49 -> 14.45 m/s
//    on a 15.65 m/s road); the runner counts those steps as overrides with cause "free_speed".
//  - kSpeedModeStrict (14, strict mode): SUMO's safe speed (bit 0) and red-light braking (bit 4) off, so the
//    controller alone keeps the car behind the leader and out of red lights; it keeps the vType's
//    acceleration and deceleration limits and right of way at unsignalized junctions (bit 3: yielding to
//    cross traffic at stop signs is not the DP's job). Measured on SUMO 1.15: with 14 a commanded 12 m/s
//    runs a red; with 31 SUMO brakes to a stop ~1.4 m before the line.
constexpr int kSpeedModeDefault = 31;
constexpr int kSpeedModeStrict = 14;  // max accel | max decel | right of way

// One phase of a signal program as SUMO holds it. `state` has one character per controlled link
// (SUMO's link states: G/g green, y/Y yellow, r/R red, u red-yellow, o/O off, s green after stop).
struct SignalPhase {
  std::string state;
  double duration_s = 0.0;      // nominal duration (the exact one for fixed-time programs)
  double min_duration_s = 0.0;  // actuated: shortest the phase can last; fixed-time: == duration_s
  double max_duration_s = 0.0;  // actuated: longest; fixed-time: == duration_s
};

enum class SignalProgramType { kFixedTime, kActuated, kOther };

// The live program of one traffic light: its phases and where it is in them now.
struct SignalProgram {
  std::string tls_id;
  std::string program_id;
  SignalProgramType type = SignalProgramType::kFixedTime;
  std::vector<SignalPhase> phases;
  int current_phase = 0;
  // SUMO's next switch time minus now. Fixed-time: exactly when the current phase ends. Actuated: the next
  // time the logic decides, so a lower bound on the end of the current phase.
  double time_to_next_switch_s = 0.0;
  // Time since the current phase began, as the bridge saw it (it watches every signal from the start).
  // elapsed_known is false while the phase is the one running when SUMO started (it may have begun before
  // t = 0 because of the program's offset); the forecast then uses no min-duration bound for it.
  double elapsed_in_phase_s = 0.0;
  bool elapsed_known = false;
  // Actuated (time gaps): per controlled link, the time from its detector to the stop line at the lane's limit
  // (the program's own induction loop; empty or 0: none known), and the program's max-gap. A car that passes
  // the detector holds the green max_gap_s longer (spat_forecast.hpp, the car's own extension).
  std::vector<double> detector_lead_s;
  double max_gap_s = 3.0;
};

// A signal on the ego's route ahead of it, as SUMO reports it for the ego (vehicle.getNextTLS).
struct SignalAhead {
  std::string tls_id;
  int link_index = -1;      // the ego's controlled link at that signal (index into SignalPhase::state)
  double distance_m = 0.0;  // from the ego's front bumper to the stop line, along the route
  char state = 'r';         // the link's state now
  SignalProgram program;
};

// The car ahead on the ego's lanes, within the sensing range.
struct LeaderInfo {
  bool present = false;
  std::string id;
  double gap_m = std::numeric_limits<double>::infinity();  // bumper to bumper (SUMO's gap plus ego minGap)
  double speed_mps = 0.0;
  double accel_mps2 = 0.0;  // SUMO's acceleration of the leader over the last step (the horizon's prediction)
};

// A lane beside the ego's, for the lane choice (runner/lane_choice.hpp).
struct NeighborLane {
  bool usable = false;  // it is on the ego's edge and continues the ego's route at least as far as its own lane
  LeaderInfo leader;    // the nearest car ahead on it within the range asked for
};

// What the ego is doing after the last step.
struct EgoState {
  double distance_m = 0.0;  // along the route (route_geometry.hpp), internal lanes included
  double odometer_m = 0.0;  // SUMO's driven distance since insertion (vehicle.getDistance)
  double speed_mps = 0.0;
  double accel_mps2 = 0.0;
  double grade = 0.0;   // rise/run at the ego's position (from SUMO's slope in degrees)
  std::string lane_id;  // internal junction lanes start with ':'
  double lane_pos_m = 0.0;
  int route_index = 0;             // index of the current (or last normal) edge in the route
  double allowed_speed_mps = 0.0;  // lane limit times the vehicle's speed factor
  // What SUMO's own driver would have driven this step (vehicle.getSpeedWithoutTraCI); with a commanded
  // speed and kSpeedModeDefault, speed_mps < command means SUMO's safe speed overrode the controller.
  double speed_without_traci_mps = 0.0;
};

struct CollisionEvent {
  std::string collider, victim, type, lane_id;
  double time_s = 0.0;
};

// A red-light violation by the ego: it crossed the stop line of `tls_id` during a step in which its
// link showed red (SUMO's state for that link in that step). SUMO itself does not report these, so the
// bridge detects them from SUMO's states and the ego's position.
struct RedLightEvent {
  std::string tls_id;
  int link_index = -1;
  char state = 'r';
  double time_s = 0.0;
  double speed_mps = 0.0;
};

// Everything that happened during the last step.
struct StepEvents {
  std::vector<CollisionEvent> collisions;    // all vehicles, as SUMO reports them
  std::vector<std::string> teleported_ids;   // vehicles that started a teleport this step
  std::vector<RedLightEvent> ego_red_light;  // the ego's violations this step
  std::vector<RedLightEvent> ego_yellow;     // the ego's entries on yellow this step (legal, but counted)
  bool ego_departed = false;
  bool ego_arrived = false;
};

// The ego's insertion.
struct EgoSpec {
  std::string id = "ego";
  std::string type_id = "ego";
  std::string route_id;            // an existing route (e.g. "ego_route"); or
  std::vector<std::string> edges;  // the route's edges (added as route "ecodrive_<id>_route"); wins if non-empty
  double depart_speed_mps = 0.0;
  std::string depart_lane = "best";
  double depart_pos_m = 0.0;
};

// ---- Read-only queries on the road network, for route_geometry.cpp ----
struct LaneInfo {
  std::string lane_id;
  std::string edge_id;
  int index = 0;
  double length_m = 0.0;
  double max_speed_mps = 0.0;
  bool internal = false;  // a junction-internal lane (id starts with ':')
};

// One outgoing link of a lane (SUMO connection).
struct LaneLink {
  std::string to_lane;   // the next normal lane
  std::string via_lane;  // the first internal lane of the connection ("" if the junction has none)
  char state = 'M';      // SUMO link state: 's' stop sign, 'w' all-way stop, 'O' signal off, 'M'/'m' ...
  // The signal that controls this link ("" if none) and its index in the program's state strings.
  std::string tls_id;
  int tls_link_index = -1;
};

// A point of the road in 3D (network coordinates, metres).
struct Point3 {
  double x = 0.0, y = 0.0, z = 0.0;
};

class TrafficSim {
 public:
  virtual ~TrafficSim() = default;

  // Start the simulation (or connect to it). Throws SimFatalError when it cannot.
  virtual void start(const SimStartSpec& spec) = 0;
  // Advance one simulation step and collect its events (lastEvents()).
  virtual void step() = 0;
  virtual double time_s() const = 0;
  virtual double stepLength_s() const = 0;
  // Vehicles still to come or in the network (0 once the demand is done).
  virtual int expectedVehicles() = 0;
  // Close the simulation; safe to call twice and after a fatal error.
  virtual void close() = 0;

  // ---- the ego ----
  // Add the ego now (it enters at the next step when its lane has room). Throws SimError on a bad route
  // or type, naming them.
  virtual void insertEgo(const EgoSpec& ego) = 0;
  // True from the step the ego entered the network until it arrives.
  virtual bool egoInNetwork() = 0;
  virtual bool egoArrived() const = 0;
  // The ego's route as SUMO holds it (normal edges only).
  virtual std::vector<std::string> egoRouteEdges() = 0;
  // Command the ego's speed for the next steps (until the next call); speed_mps < 0 hands the ego back
  // to SUMO's own driver (the baseline).
  virtual void setEgoSpeed(double speed_mps) = 0;
  virtual void setEgoSpeedMode(int mode) = 0;
  virtual EgoState egoState() = 0;
  // The car ahead within range_m of the ego's front (present = false if none).
  virtual LeaderInfo leader(double range_m) = 0;
  // The lane beside the ego's (direction +1 left, -1 right) and its leader within range_m.
  virtual NeighborLane neighborLane(int direction, double range_m) = 0;
  // Asks the ego's lane-change model for the lane beside its own (+1 left, -1 right), held for duration_s
  // while it waits for a safe gap.
  virtual void changeEgoLane(int direction, double duration_s) = 0;
  // The signals ahead on the ego's route within range_m, nearest first, with their live programs.
  virtual std::vector<SignalAhead> signalsAhead(double range_m) = 0;
  // The ego's minGap and length (from its vehicle type), metres.
  virtual double egoMinGap_m() = 0;
  virtual double egoLength_m() = 0;

  virtual const StepEvents& lastEvents() const = 0;

  // The live program of any signal (tests, plots, a forecast for a signal not yet ahead). Throws SimError
  // for an unknown id.
  virtual SignalProgram signalProgram(const std::string& tls_id) = 0;
  virtual std::vector<std::string> signalIds() = 0;

  // ---- network queries (used once per route by buildRouteGeometry) ----
  virtual bool hasEdge(const std::string& edge_id) = 0;
  virtual std::vector<LaneInfo> edgeLanes(const std::string& edge_id) = 0;
  virtual LaneInfo laneInfo(const std::string& lane_id) = 0;
  virtual std::vector<LaneLink> laneLinks(const std::string& lane_id) = 0;
  // The point at pos_m along lane_id (z from the network's elevation).
  virtual Point3 lanePoint(const std::string& lane_id, double pos_m) = 0;
  // A route from edge `from` to edge `to` as SUMO's router finds it for the ego's type (empty if none).
  virtual std::vector<std::string> findRoute(const std::string& from, const std::string& to,
                                             const std::string& type_id) = 0;
  // The edges of a route known to SUMO (throws SimError if there is no such route).
  virtual std::vector<std::string> routeEdges(const std::string& route_id) = 0;
};

// The yellow, red and green classes of SUMO's link-state characters.
inline bool isGreenState(char s) { return s == 'G' || s == 'g' || s == 's' || s == 'O' || s == 'o'; }
inline bool isYellowState(char s) { return s == 'y' || s == 'Y'; }
inline bool isRedState(char s) { return s == 'r' || s == 'R' || s == 'u'; }

}  // namespace eco::cosim
