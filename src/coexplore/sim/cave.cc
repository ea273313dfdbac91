#include "coexplore/sim/cave.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <unordered_map>
#include <vector>

namespace coexplore {

namespace {

uint64_t splitmix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// Random value in [-1, 1] attached to one lattice point.
double lattice_value(int64_t x, int64_t y, int64_t z, uint64_t seed) {
  uint64_t h = splitmix64(seed ^ 0x5bd1e995ull);
  h = splitmix64(h ^ static_cast<uint64_t>(x));
  h = splitmix64(h ^ static_cast<uint64_t>(y));
  h = splitmix64(h ^ static_cast<uint64_t>(z));
  return static_cast<double>(h >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

double value_noise(const Eigen::Vector3d& p, uint64_t seed) {
  const Eigen::Vector3d f = p.array().floor();
  const Eigen::Vector3d t = p - f;
  const Eigen::Vector3d s = t.array() * t.array() * (3.0 - 2.0 * t.array());  // smoothstep
  const int64_t x = static_cast<int64_t>(f.x()), y = static_cast<int64_t>(f.y()), z = static_cast<int64_t>(f.z());
  double acc = 0.0;
  for (int k = 0; k < 8; ++k) {
    const int dx = k & 1, dy = (k >> 1) & 1, dz = (k >> 2) & 1;
    const double w = (dx ? s.x() : 1 - s.x()) * (dy ? s.y() : 1 - s.y()) * (dz ? s.z() : 1 - s.z());
    acc += w * lattice_value(x + dx, y + dy, z + dz, seed);
  }
  return acc;
}

// Approximate distance to an ellipsoid surface (negative inside).
double ellipsoid(const Eigen::Vector3d& p, const Eigen::Vector3d& c, const Eigen::Vector3d& r) {
  const double k = ((p - c).array() / r.array()).matrix().norm();
  return (k - 1.0) * r.minCoeff();
}

double capsule(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r) {
  const Eigen::Vector3d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * ab)).norm() - r;
}

// Polynomial smooth minimum: blends chambers and passages without creases.
double smooth_min(double a, double b, double k) {
  const double h = std::clamp(0.5 + 0.5 * (b - a) / k, 0.0, 1.0);
  return b + (a - b) * h - k * h * (1.0 - h);
}

}  // namespace

double fractal_noise(const Eigen::Vector3d& p, uint64_t seed, double wavelength, int octaves) {
  double sum = 0.0, amp = 1.0, norm = 0.0, freq = 1.0 / wavelength;
  for (int o = 0; o < octaves; ++o) {
    sum += amp * value_noise(p * freq, seed + 1000003ull * static_cast<uint64_t>(o));
    norm += amp;
    amp *= 0.5;
    freq *= 2.0;
  }
  return sum / norm;
}

double cave_field(const Eigen::Vector3d& p, uint64_t seed) {
  using V = Eigen::Vector3d;
  // Free space: chambers joined by passages.
  double f = ellipsoid(p, V(0, -9, 3), V(7, 6, 3.2));                       // A: the human's chamber
  f = smooth_min(f, capsule(p, V(0, -5, 2.8), V(2, 2, 3.2), 3.0), 1.5);     // passage A -> B
  f = smooth_min(f, ellipsoid(p, V(2, 4, 3.5), V(8, 6.5, 3.6)), 1.5);       // B: area of interest
  f = smooth_min(f, capsule(p, V(2, 5, 3.2), V(-8, 11, 3.2), 2.3), 1.5);    // passage B -> C
  f = smooth_min(f, ellipsoid(p, V(-8, 11, 3.5), V(5, 3.2, 3.0)), 1.5);     // C
  f = smooth_min(f, capsule(p, V(4, -10, 2.6), V(10.5, -7, 3.0), 2.0), 1.2);  // side passage A -> D
  f = smooth_min(f, ellipsoid(p, V(11, -5.5, 3.2), V(3.3, 3.3, 2.5)), 1.2);   // D
  // Irregular rock: fractal noise on the walls (about +-0.7 m).
  f += 0.7 * fractal_noise(p, seed, 4.0, 3);
  // A rock pillar 4 m in front of the human hides the passage behind it.
  const double pillar = capsule(p, V(0, -7, -5), V(0, -7, 15), 1.3) + 0.3 * fractal_noise(p, seed + 7, 2.0, 2);
  f = std::max(f, -pillar);
  // A walkable floor: solid below a gently undulating plane.
  const double floor_z = kCaveFloorZ + 0.15 * fractal_noise(p, seed + 13, 3.0, 2);
  f = std::max(f, floor_z - p.z());
  return f;
}

TriangleMesh mesh_level_set(const std::function<double(const Eigen::Vector3d&)>& field,
                            const Eigen::Vector3d& min, const Eigen::Vector3d& max, double spacing) {
  if (!(spacing > 0)) throw std::invalid_argument(fmt::format("sampling spacing must be positive, got {}", spacing));
  if (!((max - min).array() > 2 * spacing).all()) throw std::invalid_argument("sampling box too small");
  const Eigen::Vector3i n = (((max - min) / spacing).array().ceil().cast<int>() + 1).matrix();
  const int64_t nx = n.x(), ny = n.y(), nz = n.z();
  auto id = [&](int64_t i, int64_t j, int64_t k) { return i + nx * (j + ny * k); };
  auto pos = [&](int64_t i, int64_t j, int64_t k) {
    return Eigen::Vector3d(min.x() + i * spacing, min.y() + j * spacing, min.z() + k * spacing);
  };
  std::vector<double> value(static_cast<size_t>(nx * ny * nz));
  for (int64_t k = 0; k < nz; ++k) {
    for (int64_t j = 0; j < ny; ++j) {
      for (int64_t i = 0; i < nx; ++i) {
        const bool border = i == 0 || j == 0 || k == 0 || i == nx - 1 || j == ny - 1 || k == nz - 1;
        const double v = field(pos(i, j, k));
        value[id(i, j, k)] = border ? std::max(v, 1.0) : v;
      }
    }
  }
  TriangleMesh mesh;
  std::unordered_map<uint64_t, int> edge_vertex;
  const uint64_t total = static_cast<uint64_t>(nx * ny * nz);
  // Vertex on the lattice edge (a, b); a is free (< 0), b solid (>= 0).
  auto vertex = [&](int64_t a, int64_t b) {
    const int64_t lo = std::min(a, b), hi = std::max(a, b);
    const uint64_t key = static_cast<uint64_t>(lo) * total + static_cast<uint64_t>(hi);
    auto [it, inserted] = edge_vertex.try_emplace(key, static_cast<int>(mesh.vertices.size()));
    if (inserted) {
      auto p_of = [&](int64_t g) { return pos(g % nx, (g / nx) % ny, g / (nx * ny)); };
      const double fl = value[lo], fh = value[hi];
      const double t = fl / (fl - fh);
      mesh.vertices.push_back((p_of(lo) + t * (p_of(hi) - p_of(lo))).cast<float>());
    }
    return it->second;
  };
  // Emits a triangle, flipped if needed so its normal points towards free space.
  auto emit = [&](int a, int b, int c, const Eigen::Vector3d& towards_free) {
    const Eigen::Vector3f& pa = mesh.vertices[a];
    const Eigen::Vector3d nrm = (mesh.vertices[b] - pa).cross(mesh.vertices[c] - pa).cast<double>();
    if (nrm.dot(towards_free) < 0) std::swap(b, c);
    mesh.triangles.emplace_back(a, b, c);
  };
  // Kuhn decomposition of a cube into six tetrahedra along the 0-7 diagonal
  // (corner bits: 1 = +x, 2 = +y, 4 = +z); conforming between neighbouring cubes.
  static const int tets[6][4] = {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7},
                                 {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}};
  for (int64_t k = 0; k + 1 < nz; ++k) {
    for (int64_t j = 0; j + 1 < ny; ++j) {
      for (int64_t i = 0; i + 1 < nx; ++i) {
        std::array<int64_t, 8> g;
        bool any_free = false, any_solid = false;
        for (int c = 0; c < 8; ++c) {
          g[c] = id(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
          (value[g[c]] < 0 ? any_free : any_solid) = true;
        }
        if (!(any_free && any_solid)) continue;
        for (const auto& t : tets) {
          std::array<int64_t, 4> free_v, solid_v;
          int nf = 0, ns = 0;
          for (int c : t) (value[g[c]] < 0 ? free_v[nf++] : solid_v[ns++]) = g[c];
          if (nf == 0 || ns == 0) continue;
          auto p_of = [&](int64_t gg) { return pos(gg % nx, (gg / nx) % ny, gg / (nx * ny)); };
          Eigen::Vector3d cf = Eigen::Vector3d::Zero(), cs = Eigen::Vector3d::Zero();
          for (int q = 0; q < nf; ++q) cf += p_of(free_v[q]) / nf;
          for (int q = 0; q < ns; ++q) cs += p_of(solid_v[q]) / ns;
          const Eigen::Vector3d dir = cf - cs;
          if (nf == 1) {
            emit(vertex(free_v[0], solid_v[0]), vertex(free_v[0], solid_v[1]), vertex(free_v[0], solid_v[2]), dir);
          } else if (ns == 1) {
            emit(vertex(free_v[0], solid_v[0]), vertex(free_v[1], solid_v[0]), vertex(free_v[2], solid_v[0]), dir);
          } else {
            // Two free, two solid: the quad (f0s0, f0s1, f1s1, f1s0) as two triangles.
            const int a = vertex(free_v[0], solid_v[0]), b = vertex(free_v[0], solid_v[1]);
            const int c = vertex(free_v[1], solid_v[1]), d = vertex(free_v[1], solid_v[0]);
            emit(a, b, c, dir);
            emit(a, c, d, dir);
          }
        }
      }
    }
  }
  return mesh;
}

}  // namespace coexplore
