#pragma once
// Route geometry: the ego's distance coordinate along its route, and what lies along it, read once from
// the network through TrafficSim's network queries (so it works the same over libsumo, libtraci and the
// scripted road).
//
// The coordinate s (metres) starts at the beginning of the route's first edge and runs along one chosen
// lane sequence: the first (rightmost) lane of each edge that connects to the next route edge, then the
// junction-internal lanes of that connection (SUMO's ':J_k_l' lanes; an "internal junction" gives two in a
// row), then the next edge. Lane lengths are SUMO's (3D) lengths, so s matches SUMO's own odometer on the
// chosen lanes. A vehicle on another lane of the same edge maps to edge start + lane position; on an
// internal lane outside the chosen chain, to the edge's end + lane position (lanes of one edge have equal
// lengths in netconvert networks, internal lanes of parallel connections nearly so).
//
// Along s: the speed limit of each lane span (internal lanes capped at the faster of their neighbours, so a
// junction does not show a short spike of its geometric internal speed), the elevation sampled from the
// lane shapes (z from the network's node elevations) and the grade between samples, the stop lines of the
// signals on the route (the end of the incoming lane whose link a signal controls) and of the stop signs
// (links in state 's' stop or 'w' all-way stop).
//
// toRouteSpec() hands all of it to the DP's eco::route::buildRoute (controller/route/route.hpp).
#include <string>
#include <vector>

#include "cosim/traffic_sim.hpp"
#include "route/route.hpp"

namespace eco::cosim {

struct RouteSpan {
  std::string lane_id;
  std::string edge_id;
  bool internal = false;
  int route_index = 0;  // the normal route edge it is, or follows (internal lanes)
  double start_m = 0.0;
  double length_m = 0.0;
  double speed_limit_mps = 0.0;  // after the internal-lane cap above
};

struct RouteSignalRef {
  int id = 0;  // the DP's signal id (index in RouteGeometry::signals)
  std::string tls_id;
  int link_index = -1;      // on the chosen lane sequence
  double position_m = 0.0;  // stop line
};

struct RouteStopSign {
  double position_m = 0.0;  // stop line
  std::string lane_id;      // the incoming lane
  char link_state = 's';
};

struct RouteGeometry {
  std::vector<std::string> edges;
  std::vector<RouteSpan> spans;      // in driving order, contiguous from 0 to length_m
  std::vector<double> edge_start_m;  // per route edge
  std::vector<RouteSignalRef> signals;
  std::vector<RouteStopSign> stop_signs;
  double length_m = 0.0;
  // Elevation samples along s (at least every sample_step_m and at every span boundary).
  std::vector<double> sample_s_m;
  std::vector<double> elevation_m;

  // Route coordinate of a vehicle at (route_index, lane, position on lane), as SUMO reports them.
  double distanceOf(int route_index, const std::string& lane_id, double lane_pos_m) const;
  double speedLimitAt(double s_m) const;
  // Grade (rise over distance along the road) at s_m, from the elevation samples around it.
  double gradeAt(double s_m) const;
  double elevationAt(double s_m) const;
  // The route signal with this tls id whose stop line is nearest position_m, within tol_m; -1 if none.
  int matchSignal(const std::string& tls_id, double position_m, double tol_m = 30.0) const;
  // The distance from s_m to the nearest signal or stop-sign line at or ahead of it (+inf: none).
  double distanceToNextLine_m(double s_m) const;
  // For eco::route::buildRoute: speed and grade zones, signals (ids as here) and stop signs.
  eco::route::RouteSpec toRouteSpec(const std::string& name, double dd_m) const;
};

// Build the geometry of `edges` (normal edges, in driving order). Throws std::invalid_argument naming the
// edge when an edge is not in the network or two consecutive edges are not connected.
RouteGeometry buildRouteGeometry(TrafficSim& sim, const std::vector<std::string>& edges, double sample_step_m = 10.0);

// The route signals at least min_ahead_m ahead of the ego at distance_m that are not among known_ids (the
// route signals SUMO's signalsAhead reported and matchSignal placed), read from their programs as the
// corridor's signal controllers would broadcast them (V2I): the corridor DP needs every fixed-time program
// of the trip from the start. SUMO 1.15's getNextTLS looks about 3 km ahead, and beyond ~3 km its distances
// can be off by hundreds of metres (mixed: TL03 reported at 4236 m, its line is at 3944 m), so such a
// signal is not matched until it is nearer. Signals whose link on the route is unknown are left out.
std::vector<SignalAhead> routeSignalsBeyond(TrafficSim& sim, const RouteGeometry& g, double distance_m,
                                            const std::vector<int>& known_ids, double min_ahead_m);

}  // namespace eco::cosim
