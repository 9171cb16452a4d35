#include "cosim/route_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace eco::cosim {
namespace {

std::string edgeOfLane(const std::string& lane_id) {
  const auto us = lane_id.rfind('_');
  return us == std::string::npos ? lane_id : lane_id.substr(0, us);
}

void checkRouteEdges(TrafficSim& sim, const std::vector<std::string>& edges, double sample_step_m) {
  if (edges.empty()) throw std::invalid_argument("ego route: no edges");
  if (!(sample_step_m > 0.0)) throw std::invalid_argument("route geometry: sample_step_m must be > 0");
  for (const auto& e : edges) {
    if (e.empty() || e[0] == ':')
      throw std::invalid_argument("ego route: edge '" + e + "' is an internal edge; give normal edges only");
    if (!sim.hasEdge(e)) throw std::invalid_argument("ego route: edge '" + e + "' is not in the network");
  }
}

// Appends lane li as the next span of g; g->length_m is the distance covered so far.
void addSpan(RouteGeometry* g, const LaneInfo& li, int route_index) {
  RouteSpan sp;
  sp.lane_id = li.lane_id;
  sp.edge_id = li.edge_id;
  sp.internal = li.internal;
  sp.route_index = route_index;
  sp.start_m = g->length_m;
  sp.length_m = li.length_m;
  sp.speed_limit_mps = li.max_speed_mps;
  g->spans.push_back(sp);
  g->length_m += li.length_m;
}

// The rightmost lane of edge (lanes) with a link onto next_edge, and that link.
struct Connection {
  const LaneInfo* from = nullptr;
  LaneLink link;
};

Connection connectionTo(TrafficSim& sim, const std::vector<LaneInfo>& lanes, const std::string& edge,
                        const std::string& next_edge) {
  for (const auto& li : lanes) {
    for (const auto& l : sim.laneLinks(li.lane_id)) {
      if (edgeOfLane(l.to_lane) == next_edge) return Connection{&li, l};
    }
  }
  throw std::invalid_argument("ego route: edge '" + edge + "' is not connected to the next route edge '" + next_edge +
                              "' (no lane of it has a link there)");
}

// The stop line at the end of the connection's lane (at g->length_m): a signal's or a stop sign's.
void addStopLine(RouteGeometry* g, const Connection& c) {
  const double line_m = g->length_m;
  if (!c.link.tls_id.empty()) {
    RouteSignalRef r;
    r.id = static_cast<int>(g->signals.size());
    r.tls_id = c.link.tls_id;
    r.link_index = c.link.tls_link_index;
    r.position_m = line_m;
    g->signals.push_back(r);
  } else if (c.link.state == 's' || c.link.state == 'w') {
    g->stop_signs.push_back(RouteStopSign{line_m, c.from->lane_id, c.link.state});
  }
}

// The junction's internal lanes of the connection, up to the next route edge.
void addInternalLanes(TrafficSim& sim, RouteGeometry* g, const LaneLink& link, const std::string& next_edge,
                      int route_index) {
  std::string via = link.via_lane;
  for (int guard = 0; !via.empty() && guard < 16; ++guard) {
    addSpan(g, sim.laneInfo(via), route_index);
    std::string next_via;
    for (const auto& l : sim.laneLinks(via)) {
      if (l.to_lane == link.to_lane || edgeOfLane(l.to_lane) == next_edge) {
        next_via = (l.via_lane == via) ? "" : l.via_lane;
        break;
      }
    }
    via = next_via;
  }
}

// Internal lanes: no faster than the faster of the lanes before and after them.
void capInternalSpeeds(RouteGeometry* g) {
  std::vector<RouteSpan>& spans = g->spans;
  for (size_t k = 0; k < spans.size(); ++k) {
    if (!spans[k].internal) continue;
    double before = 0.0, after = 0.0;
    for (size_t j = k; j-- > 0;) {
      if (!spans[j].internal) {
        before = spans[j].speed_limit_mps;
        break;
      }
    }
    for (size_t j = k + 1; j < spans.size(); ++j) {
      if (!spans[j].internal) {
        after = spans[j].speed_limit_mps;
        break;
      }
    }
    const double cap = std::max(before, after);
    if (cap > 0.0) spans[k].speed_limit_mps = std::min(spans[k].speed_limit_mps, cap);
  }
}

// Elevation samples: span ends and every sample_step_m inside.
void sampleElevation(TrafficSim& sim, double sample_step_m, RouteGeometry* g) {
  for (const auto& sp : g->spans) {
    const int n = std::max(1, static_cast<int>(std::ceil(sp.length_m / sample_step_m)));
    for (int k = 0; k <= n; ++k) {
      const double pos = sp.length_m * k / n;
      const double s_here = sp.start_m + pos;
      if (!g->sample_s_m.empty() && s_here <= g->sample_s_m.back() + 1e-6) continue;
      g->sample_s_m.push_back(s_here);
      g->elevation_m.push_back(sim.lanePoint(sp.lane_id, pos).z);
    }
  }
  if (g->sample_s_m.size() == 1) {  // a zero-length route: keep two samples so gradeAt() has an interval
    g->sample_s_m.push_back(g->sample_s_m[0] + 1.0);
    g->elevation_m.push_back(g->elevation_m[0]);
  }
}

}  // namespace

RouteGeometry buildRouteGeometry(TrafficSim& sim, const std::vector<std::string>& edges, double sample_step_m) {
  checkRouteEdges(sim, edges, sample_step_m);
  RouteGeometry g;
  g.edges = edges;
  const int n = static_cast<int>(edges.size());
  for (int i = 0; i < n; ++i) {
    const auto lanes = sim.edgeLanes(edges[i]);
    if (lanes.empty()) throw std::invalid_argument("ego route: edge '" + edges[i] + "' has no lanes");
    g.edge_start_m.push_back(g.length_m);
    if (i + 1 == n) {
      addSpan(&g, lanes.front(), i);
      break;
    }
    const Connection c = connectionTo(sim, lanes, edges[i], edges[i + 1]);
    addSpan(&g, *c.from, i);
    addStopLine(&g, c);
    addInternalLanes(sim, &g, c.link, edges[i + 1], i);
  }
  capInternalSpeeds(&g);
  sampleElevation(sim, sample_step_m, &g);
  return g;
}

double RouteGeometry::distanceOf(int route_index, const std::string& lane_id, double lane_pos_m) const {
  const bool internal = !lane_id.empty() && lane_id[0] == ':';
  const int n = static_cast<int>(edges.size());
  route_index = std::clamp(route_index, 0, n - 1);
  if (!internal) {
    // The lane's edge, searched from the route index on (a route may pass an edge twice).
    const std::string e = edgeOfLane(lane_id);
    for (int i = route_index; i < n; ++i) {
      if (edges[i] == e) return edge_start_m[i] + lane_pos_m;
    }
    for (int i = route_index; i-- > 0;) {
      if (edges[i] == e) return edge_start_m[i] + lane_pos_m;
    }
    return edge_start_m[route_index] + lane_pos_m;
  }
  for (const auto& sp : spans) {
    if (sp.internal && sp.lane_id == lane_id && sp.route_index == route_index) return sp.start_m + lane_pos_m;
  }
  for (const auto& sp : spans) {
    if (sp.internal && sp.lane_id == lane_id) return sp.start_m + lane_pos_m;
  }
  // Another connection's internal lane: after the end of the edge it follows.
  double end = length_m;
  for (const auto& sp : spans) {
    if (!sp.internal && sp.route_index == route_index) end = sp.start_m + sp.length_m;
  }
  return end + lane_pos_m;
}

double RouteGeometry::speedLimitAt(double s_m) const {
  if (spans.empty()) return 0.0;
  for (const auto& sp : spans) {
    if (s_m < sp.start_m + sp.length_m) return sp.speed_limit_mps;
  }
  return spans.back().speed_limit_mps;
}

double RouteGeometry::elevationAt(double s_m) const {
  if (sample_s_m.empty()) return 0.0;
  if (s_m <= sample_s_m.front()) return elevation_m.front();
  if (s_m >= sample_s_m.back()) return elevation_m.back();
  const auto it = std::upper_bound(sample_s_m.begin(), sample_s_m.end(), s_m);
  const size_t k = static_cast<size_t>(it - sample_s_m.begin());
  const double f = (s_m - sample_s_m[k - 1]) / (sample_s_m[k] - sample_s_m[k - 1]);
  return elevation_m[k - 1] + f * (elevation_m[k] - elevation_m[k - 1]);
}

double RouteGeometry::gradeAt(double s_m) const {
  if (sample_s_m.size() < 2) return 0.0;
  auto it = std::upper_bound(sample_s_m.begin(), sample_s_m.end(), s_m);
  size_t k = static_cast<size_t>(it - sample_s_m.begin());
  k = std::clamp<size_t>(k, 1, sample_s_m.size() - 1);
  return (elevation_m[k] - elevation_m[k - 1]) / (sample_s_m[k] - sample_s_m[k - 1]);
}

int RouteGeometry::matchSignal(const std::string& tls_id, double position_m, double tol_m) const {
  int best = -1;
  double best_d = tol_m;
  for (const auto& r : signals) {
    const double d = std::fabs(r.position_m - position_m);
    if (r.tls_id == tls_id && d <= best_d) {
      best = r.id;
      best_d = d;
    }
  }
  return best;
}

eco::route::RouteSpec RouteGeometry::toRouteSpec(const std::string& name, double dd_m) const {
  eco::route::RouteSpec spec;
  spec.name = name;
  spec.length_m = static_cast<float>(length_m);
  spec.dd_m = static_cast<float>(dd_m);
  for (const auto& sp : spans) {
    const float v = static_cast<float>(sp.speed_limit_mps);
    if (!spec.speed.empty() && spec.speed.back().v_max_mps == v) continue;
    spec.speed.push_back({static_cast<float>(sp.start_m), v, 0.0f});
  }
  for (size_t k = 0; k + 1 < sample_s_m.size(); ++k) {
    const double ds = sample_s_m[k + 1] - sample_s_m[k];
    const float theta =
        static_cast<float>(std::asin(std::clamp((elevation_m[k + 1] - elevation_m[k]) / ds, -1.0, 1.0)));
    if (!spec.grade.empty() && std::fabs(spec.grade.back().grade_rad - theta) < 1e-5f) continue;
    spec.grade.push_back({static_cast<float>(sample_s_m[k]), theta});
  }
  for (const auto& r : signals) spec.signals.push_back({r.id, static_cast<float>(r.position_m)});
  for (const auto& st : stop_signs) spec.stop_signs_m.push_back(static_cast<float>(st.position_m));
  return spec;
}

double RouteGeometry::distanceToNextLine_m(double s_m) const {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& sig : signals) {
    if (sig.position_m >= s_m) d = std::min(d, sig.position_m - s_m);
  }
  for (const auto& st : stop_signs) {
    if (st.position_m >= s_m) d = std::min(d, st.position_m - s_m);
  }
  return d;
}

std::vector<SignalAhead> routeSignalsBeyond(TrafficSim& sim, const RouteGeometry& g, double distance_m,
                                            const std::vector<int>& known_ids, double min_ahead_m) {
  std::vector<SignalAhead> out;
  for (const RouteSignalRef& r : g.signals) {  // in route order
    const double ahead_m = r.position_m - distance_m;
    if (ahead_m < min_ahead_m || r.link_index < 0) continue;
    if (std::find(known_ids.begin(), known_ids.end(), r.id) != known_ids.end()) continue;
    SignalAhead a;
    a.tls_id = r.tls_id;
    a.link_index = r.link_index;
    a.distance_m = ahead_m;
    a.program = sim.signalProgram(r.tls_id);
    const std::string& state = a.program.phases.at(a.program.current_phase).state;
    if (r.link_index >= static_cast<int>(state.size())) continue;
    a.state = state[r.link_index];
    out.push_back(std::move(a));
  }
  return out;
}

}  // namespace eco::cosim
