#include <valvefsi/core/exceptions.h>

#include <valvefsi/contact/response.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

namespace valvefsi
{
  namespace contact
  {
    void
    ContactResponse::initialize(const ContactBodies &bodies, const ContactSettings &s)
    {
      b        = bodies;
      settings = s;
      if (!(settings.search_distance > 0.))
        throw InputError("contact: the search distance must be > 0");
    }

    namespace
    {
      /// Area-weighted node normals of the current surfaces.
      std::vector<Eigen::Vector3d>
      node_normals(const SurfaceSet &s)
      {
        std::vector<Eigen::Vector3d> n(s.x.size(), Eigen::Vector3d::Zero());
        for (const auto &t : s.triangles)
          {
            const Eigen::Vector3d a = (s.x[t[1]] - s.x[t[0]]).cross(s.x[t[2]] - s.x[t[0]]);
            for (const int v : t)
              n[v] += a;
          }
        for (auto &v : n)
          if (v.norm() > 0.)
            v.normalize();
        return n;
      }
    } // namespace

    bool
    ContactResponse::admissible(const Candidate &c) const
    {
      const auto &s = b.surfaces;
      if (s.node_body[c.node] != s.triangle_body[c.triangle])
        return true;
      // self-contact: not the node's own neighbourhood (in-plane neighbours sit at distance
      // ~0), and only surfaces that face each other
      const auto &near = b.near[c.node];
      for (const int v : s.triangles[c.triangle])
        if (std::binary_search(near.begin(), near.end(), v))
          return false;
      return true;
    }

    bool
    ContactResponse::measure(const Pair                         &p,
                             const std::vector<Eigen::Vector3d> &x,
                             double                             &d,
                             double                              w[3],
                             Eigen::Vector3d                    &n) const
    {
      const auto           &t  = b.surfaces.triangles[p.triangle];
      const auto           &x0 = x[t[0]], &x1 = x[t[1]], &x2 = x[t[2]];
      const Eigen::Vector3d e1 = x1 - x0, e2 = x2 - x0;
      n                  = e1.cross(e2);
      const double area2 = n.norm();
      if (!(area2 > 0.))
        return false;
      n /= area2;
      n *= p.side;
      const Eigen::Vector3d r = x[p.node] - x0;
      d                       = r.dot(n);
      // barycentric coordinates of the projection
      const Eigen::Vector3d q = r - d * n;
      const double          a = e1.dot(e1), bb = e1.dot(e2), c = e2.dot(e2);
      const double          r1 = q.dot(e1), r2 = q.dot(e2), det = a * c - bb * bb;
      const double          xi = (c * r1 - bb * r2) / det, eta = (a * r2 - bb * r1) / det;
      w[0]             = 1. - xi - eta;
      w[1]             = xi;
      w[2]             = eta;
      const double tol = 1e-9;
      return w[0] >= -tol && w[1] >= -tol && w[2] >= -tol;
    }

    void
    ContactResponse::gap_coefficients(const int                            nodes[4],
                                      const double                         g[4],
                                      std::vector<std::pair<int, double>> &coefficient) const
    {
      coefficient.clear();
      for (int i = 0; i < 4; ++i)
        for (const auto &sw : b.stencil[nodes[i]])
          {
            bool merged = false;
            for (auto &[dof, c] : coefficient)
              if (dof == sw.dof)
                {
                  c += g[i] * sw.w;
                  merged = true;
                  break;
                }
            if (!merged)
              coefficient.emplace_back(sw.dof, g[i] * sw.w);
          }
    }

    void
    ContactResponse::save(CheckpointWriter &out) const
    {
      std::ostringstream own;
      CheckpointWriter   ow(own);
      save_state(ow);
      out << std::uint64_t(b.reference.size()) << std::uint64_t(b.surfaces.triangles.size())
          << std::uint64_t(step_count) << last_side << own.str();
    }

    void
    ContactResponse::load(CheckpointReader &in, const bool own_state)
    {
      std::uint64_t nodes = 0, triangles = 0, steps = 0;
      in >> nodes >> triangles >> steps >> last_side;
      if (nodes != b.reference.size() || triangles != b.surfaces.triangles.size())
        throw InputError("checkpoint: its contact surfaces have " + std::to_string(nodes) +
                         " nodes and " + std::to_string(triangles) + " triangles, this scene's " +
                         std::to_string(b.reference.size()) + " and " +
                         std::to_string(b.surfaces.triangles.size()));
      step_count = steps;
      std::string own;
      in >> own;
      if (own_state)
        {
          std::istringstream oin(own);
          CheckpointReader   oreader(oin, "contact response state");
          load_state(oreader);
        }
    }

    void
    ContactResponse::begin_step(const Eigen::VectorXd &u_old, const Eigen::VectorXd &external)
    {
      b.update(u_old);
      x_old = b.surfaces.x;
      const auto candidates =
        find_contacts(b.surfaces, settings.search_distance, settings.self_contact);
      const auto normals =
        settings.self_contact ? node_normals(b.surfaces) : std::vector<Eigen::Vector3d>();
      const double                          eps = 1e-9 * settings.search_distance;
      std::map<std::pair<int, int>, double> sides;
      pairs.clear();
      for (const auto &c : candidates)
        {
          if (!admissible(c))
            continue;
          const auto           &s    = b.surfaces;
          const bool            same = s.node_body[c.node] == s.triangle_body[c.triangle];
          const auto           &t    = s.triangles[c.triangle];
          const Eigen::Vector3d nt =
            (s.x[t[1]] - s.x[t[0]]).cross(s.x[t[2]] - s.x[t[0]]).normalized();
          double     side;
          const auto last = last_side.find({c.node, c.triangle});
          if (last != last_side.end() && keeps_sides())
            {
              side = last->second; // a watched pair keeps its side (penalty: d < 0 at rest)
              // unless the node is beside the triangle and behind its plane by more than half
              // the touch distance: it went round an edge, not through the facet, and is on
              // the other side now. A resting penalty contact sits about F / k deep, far less
              // (1-2 um on the closed valve, where the bound is 13 um); the bound's history is
              // in doc/theory/dynamics-contact.md.
              double          d = std::numeric_limits<double>::quiet_NaN(), w[3];
              Eigen::Vector3d n;
              if (!measure({c.node, c.triangle, side}, s.x, d, w, n) &&
                  d < -0.5 * settings.touch_distance)
                side = -side;
            }
          else if (c.distance > eps)
            side = 1.;
          else if (c.distance < -eps)
            side = -1.;
          else // on the surface (projected at the last step): keep the side it came from
            side = last != last_side.end() ? last->second : 1.;
          if (!settings.two_sided && side < 0.)
            continue; // outer side only (thesis 2.3)
          // self-contact: two parts of one oriented sheet that touch have opposite normals
          // (outer on outer, or inner on inner side); in-plane neighbours have equal ones
          if (same && normals[c.node].dot(nt) > 0.)
            continue;
          pairs.push_back({c.node, c.triangle, side});
          sides[{c.node, c.triangle}] = side;
        }
      last_side.swap(sides);
      ++step_count;
      external_force = external;
      nodal_external.assign(b.reference.size(), 0.);
      if (external.size())
        for (unsigned int i = 0; i < b.reference.size(); ++i)
          nodal_external[i] = external.segment<3>(b.dof[i]).norm();
    }

    void
    ContactResponse::add_forces(const Eigen::VectorXd &,
                                Eigen::VectorXd &,
                                std::vector<Eigen::Triplet<double>> *)
    {}

    bool
    ContactResponse::correct(Eigen::VectorXd &,
                             Eigen::VectorXd &,
                             Eigen::VectorXd &,
                             ContactStatistics &)
    {
      return false;
    }

    bool
    ContactResponse::end_step(Eigen::VectorXd &u, Eigen::VectorXd &v, Eigen::VectorXd &a)
    {
      ContactStatistics &stats = step_statistics;
      stats                    = ContactStatistics();
      stats.candidates         = pairs.size();
      b.update(u);
      // deepest penetration before the response
      for (const auto &p : pairs)
        {
          double          d, w[3];
          Eigen::Vector3d n;
          if (measure(p, b.surfaces.x, d, w, n) && d < 0. && -d < settings.search_distance)
            stats.max_penetration = std::max(stats.max_penetration, -d);
        }
      const bool changed = correct(u, v, a, stats);
      if (changed)
        b.update(u);
      // touching nodes after the response
      std::vector<char> &touching = stats.touching;
      touching.assign(b.reference.size(), 0);
      for (const auto &p : pairs)
        {
          double          d, w[3];
          Eigen::Vector3d n;
          if (!measure(p, b.surfaces.x, d, w, n) || -d >= settings.search_distance)
            continue;
          if (d <= settings.touch_distance)
            touching[p.node] = 1;
          if (d < 0.)
            stats.max_penetration_after = std::max(stats.max_penetration_after, -d);
        }
      for (const char t : touching)
        stats.active += t;
      if (stats.active > 0)
        stats.positions = b.surfaces.x;
      max_penetration_seen[0] = std::max(max_penetration_seen[0], stats.max_penetration);
      max_penetration_seen[1] = std::max(max_penetration_seen[1], stats.max_penetration_after);
      return changed;
    }

    /// Detection and statistics only.
    class NoResponse : public ContactResponse
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &)
      {}
      explicit NoResponse(dealii::ParameterHandler &) {}
    };

    VALVEFSI_REGISTER_CONTACT_RESPONSE(NoResponse,
                                       "none",
                                       "detection and statistics only, no contact forces.")
  } // namespace contact
} // namespace valvefsi
