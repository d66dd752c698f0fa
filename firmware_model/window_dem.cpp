// The reduced-order DEM core (window_dem.hpp): spheres in a window travelling with the blade.
#include "firmware_model/window_dem.hpp"

#include "firmware_model/contact/hertz_mindlin.hpp"
#include "firmware_model/contact/rolling_resistance.hpp"
#include "firmware_model/rigid_dimer.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace recoat::firmware {
namespace {

using V3 = contact::Vector3<double>;
constexpr double kPi = 3.14159265358979323846;

// splitmix64 (Steele, Lea & Flood, OOPSLA 2014): a counter-based generator, so a run's random
// numbers depend only on the seed and how many were drawn, never on timing.
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Volume of a sphere of radius r centred at height zc inside the slab z0 < z < z1: the sphere
// minus the caps cut off above z1 and below z0 (cap of height a: pi a^2 (3r - a) / 3).
double sphere_slab_volume(double r, double zc, double z0, double z1) {
  const double full = 4.0 / 3.0 * kPi * r * r * r;
  auto cap = [&](double a) {
    a = std::clamp(a, 0.0, 2 * r);
    return kPi * a * a * (3 * r - a) / 3.0;
  };
  const double above = cap(zc + r - z1);  // part above the slab's top
  const double below = cap(z0 - (zc - r));
  return std::max(0.0, full - above - below);
}

// Closest point of the half-plane {y = y_plane, z >= z_edge} (a plate edge-on, x unbounded) to
// (y, z), returned as (dy, dz) from the point to the sphere centre.
inline void plate_offset(double y, double z, double y_plane, double z_edge, double& dy, double& dz) {
  dy = y - y_plane;
  dz = z < z_edge ? z - z_edge : 0.0;
}

// Closest point of the blade's cross-section {y0 <= y <= y1, z >= z_edge}.
inline void blade_offset(double y, double z, double y0, double y1, double z_edge, double& dy, double& dz) {
  const double cy = std::clamp(y, y0, y1);
  const double cz = std::max(z, z_edge);
  dy = y - cy;
  dz = z - cz;
}

// The nearest periodic image of a difference of two x in [0, W): |dx| < W, so one branch does
// (std::round is a libm call: 9 % of a run's instructions before this).
inline double nearest_image(double dx, double W) {
  if (dx > 0.5 * W) return dx - W;
  if (dx < -0.5 * W) return dx + W;
  return dx;
}

// x brought back into [0, W) after a move of less than W.
inline double wrapped_x(double x, double W) { return x < 0 ? x + W : (x >= W ? x - W : x); }

// Mass fraction to number fraction, both sands having the same size distribution.
double silica_number_fraction(const SandAndMachine& sand, double mass_fraction) {
  const double ns = mass_fraction / sand.silica_density_kg_m3, nc = (1 - mass_fraction) / sand.ceramsite_density_kg_m3;
  return ns + nc > 0 ? ns / (ns + nc) : 0;
}

// The fastest speed check_commands lets through (predictor.cpp): the grid must hold the active
// stretch at it.
constexpr double kMaxCommandSpeed_mm_s = 1000;

// kDormant: an old layer's grain, fixed until the blade comes near (old_layer_mobile_ahead_mm).
enum State : std::uint8_t { kMobile = 0, kFrozen = 1, kSubstrate = 2, kDormant = 3 };
constexpr double kNoPileDrop = std::numeric_limits<double>::infinity();
enum Material : std::uint8_t { kCeramsite = 0, kSilica = 1 };
enum Wall : int { kBlade = 0, kFrontWall = 1, kPlatform = 2 };
enum Body : std::uint8_t { kSingle = 0, kDimerLead = 1, kDimerTail = 2 };

}  // namespace

std::uint64_t WindowSettings::hash() const {
  // FNV-1a over the fields' bytes, field by field (no padding bytes read).
  std::uint64_t h = 1469598103934665603ULL;
  auto mix = [&](const void* p, std::size_t n) {
    const unsigned char* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ULL;
  };
  for (const WindowSettingField& f : kWindowSettingFields) {
    if (f.added_later() && this->*f.member == f.absent) continue;  // as before the field existed
    mix(&(this->*f.member), sizeof(double));
  }
  mix(&capacity, sizeof capacity);
  // Not the seed (since model version 3): it draws one sample of the same model, and a
  // calibration fitted on seeds 1..6 holds for seed 7 as for seed 1 (so `recoat predict --window
  // seed=K` and an average over seeds can use the shipped calibration).
  return h;
}

WindowDem::WindowDem(const SandAndMachine& sand, const WindowSettings& s) : sand_(sand), settings_(s) {
  auto positive = [](double v, const char* name) {
    if (!(v > 0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("window settings: ") + name + " = " + std::to_string(v) +
                                  " must be a positive number");
  };
  positive(s.width_mm, "width_mm");
  positive(s.feed_height_mm, "feed_height_mm");
  positive(s.feed_trials_per_mm2_us, "feed_trials_per_mm2_us");
  positive(s.active_behind_ms, "active_behind_ms");
  positive(s.frozen_behind_mm, "frozen_behind_mm");
  positive(s.measure_mm, "measure_mm");
  positive(s.bin_mm, "bin_mm");
  positive(s.stiffness_factor, "stiffness_factor");
  positive(s.step_fraction, "step_fraction");
  positive(s.particle_scale, "particle_scale");
  positive(s.silica_sphere_scale, "silica_sphere_scale");
  if (s.silica_sphere_scale < 0.5 || s.silica_sphere_scale > 1.5)
    throw std::invalid_argument("window settings: silica_sphere_scale = " + std::to_string(s.silica_sphere_scale) +
                                " is outside 0.5-1.5 (a clump's extents lie within 0.8-1.4 of its equal-volume diameter)");
  if (!(s.silica_dimer_length == 0 ||
        (s.silica_dimer_length > s.silica_sphere_scale && s.silica_dimer_length <= 2 * s.silica_sphere_scale)))
    throw std::invalid_argument("window settings: silica_dimer_length = " + std::to_string(s.silica_dimer_length) +
                                " must be 0 (a sphere) or lie above silica_sphere_scale and at most twice it (" +
                                std::to_string(s.silica_sphere_scale) + ")");
  if (!(s.warmup_mm >= 0)) throw std::invalid_argument("window settings: warmup_mm must be >= 0");
  if (!(s.prefeed_s >= 0)) throw std::invalid_argument("window settings: prefeed_s must be >= 0");
  if (!(s.carry_pile == 0 || s.carry_pile == 1))
    throw std::invalid_argument("window settings: carry_pile = " + std::to_string(s.carry_pile) + " must be 0 or 1");
  if (!std::isfinite(s.cold_warmup_mm))
    throw std::invalid_argument("window settings: cold_warmup_mm must be a number (negative: warmup_mm)");
  if (!(s.cold_after_change == 0 || s.cold_after_change == 1))
    throw std::invalid_argument("window settings: cold_after_change = " + std::to_string(s.cold_after_change) +
                                " must be 0 or 1");
  if (!std::isfinite(s.drop_pile_after_mm))
    throw std::invalid_argument("window settings: drop_pile_after_mm must be a number (negative: never)");
  if (s.step_fraction > 0.5)
    throw std::invalid_argument("window settings: step_fraction = " + std::to_string(s.step_fraction) +
                                " is above 0.5 of the Rayleigh time (unstable)");
  const double d_max_mm = sand.max_diameter_mm * s.particle_scale * std::max(1.0, s.silica_sphere_scale);
  d_max_m_ = d_max_mm * 1e-3;
  // A sphere must not touch two images of another across the periodic width.
  if (s.width_mm < 2.2 * d_max_mm)
    throw std::invalid_argument("window settings: width_mm = " + std::to_string(s.width_mm) +
                                " is below 2.2 largest scaled diameters (" + std::to_string(2.2 * d_max_mm) + " mm)");
  if (s.capacity < 100 || s.capacity > 1000000)
    throw std::invalid_argument("window settings: capacity = " + std::to_string(s.capacity) +
                                " is outside 100 .. 1000000");
  if (s.measure_mm / s.bin_mm > 4096) throw std::invalid_argument("window settings: more than 4096 bins");
  const std::size_t n = std::size_t(s.capacity);
  for (auto* a : {&x_, &y_, &z_, &vx_, &vy_, &vz_, &wx_, &wy_, &wz_, &fx_, &fy_, &fz_, &tx_, &ty_, &tz_, &radius_,
                  &mass_, &inv_mass_, &inv_inertia_})
    a->assign(n, 0.0);
  material_.assign(n, 0);
  state_.assign(n, 0);
  body_.assign(n, kSingle);
  slot_partner_.assign(n * kSlots, -1);
  slot_stamp_.assign(n * kSlots, 0);
  slot_xi_.assign(n * kSlots * 3, 0.0);
  wall_used_.assign(n * kWalls, 0);
  near_walls_.assign(n, 0);
  wall_xi_.assign(n * kWalls * 3, 0.0);
  next_in_cell_.assign(n, -1);
  next_mobile_.assign(n, -1);
  for (auto* a : {&built_x_, &built_y_, &built_z_}) a->assign(n, 0.0);
  cell_of_.assign(n, 0);
  remap_.assign(n, -1);
  for (auto* a : {&deposit_x_, &deposit_y_, &deposit_z_, &deposit_r_}) a->assign(n, 0.0);
  deposit_material_.assign(n, 0);
  for (auto* a : {&pile_x_, &pile_y_, &pile_z_, &pile_vx_, &pile_vy_, &pile_vz_, &pile_wx_, &pile_wy_, &pile_wz_,
                  &pile_radius_, &pile_mass_, &pile_inv_mass_, &pile_inv_inertia_})
    a->assign(n / 2, 0.0);
  pile_material_.assign(n / 2, 0);
  pile_body_.assign(n / 2, kSingle);
  tile_count_ = 0;
  for (auto* a : {&tile_x_, &tile_y_, &tile_z_, &tile_r_}) a->assign(n, 0.0);
  tile_material_.assign(n, 0);
  bin_volume_m3_.assign(std::size_t(std::ceil(s.measure_mm / s.bin_mm)) * kMaxSegments + kMaxSegments, 0.0);

  // The grid: cells at least one largest diameter wide, across the whole periodic width when it
  // holds fewer than three (so no pair is found twice through the wrap).
  // Verlet skin: pairs closer than r_i + r_j + skin are listed; the list is rebuilt before two
  // grains' moves can add up to the skin (list_may_miss_contact; Allen & Tildesley, Computer
  // Simulation of Liquids, 2nd ed. 2017, §5.3). 0.35 of the largest diameter since model
  // version 7 (0.25 before: of 0.15-0.35 the fastest with E x 0.1, docs/accuracy.md, "Paying for
  // the settling"): with the softer sand's longer step a grain moves further a step and the list
  // was rebuilt every 8.3 steps (the pair search 32 % of the instructions); 0.35 rebuilds it
  // every 13 steps and takes 10 % fewer instructions a layer (0.5: every 20, the same). The
  // skin changes which pairs are listed, never which touch; the feed and the freezing run at each
  // rebuild, so it changes the bits.
  skin_m_ = 0.35 * d_max_mm * 1e-3;
  cell_m_ = (d_max_mm * 1e-3 + skin_m_) * 1.0001;
  width_m_ = s.width_mm * 1e-3;
  cells_x_ = int(std::floor(width_m_ / cell_m_));
  if (cells_x_ < 3) cells_x_ = 1;
  cell_x_m_ = width_m_ / cells_x_;
  // Along y: from behind the frozen zone to the pile's front; along z: the platform of two
  // stacked layers up to the feed column's top. Sizes fixed at construction (max thickness 1 mm).
  behind_m_ = (sand.blade_thickness_mm + kMaxCommandSpeed_mm_s * s.active_behind_ms * 1e-3 + s.frozen_behind_mm) * 1e-3 +
              2 * cell_m_;
  ahead_m_ = (sand.slot_width_mm + 2.5) * 1e-3;
  cells_y_ = int(std::ceil((behind_m_ + ahead_m_) / cell_m_)) + 1;
  bottom_m_ = -2.2e-3 - 2 * cell_m_;  // below two 1 mm layers
  const double top_m = (sand.slot_height_mm + s.feed_height_mm) * 1e-3 + 3 * cell_m_;
  cells_z_ = int(std::ceil((top_m - bottom_m_) / cell_m_)) + 1;
  cell_head_.assign(std::size_t(cells_x_) * cells_y_ * cells_z_, -1);
  mobile_head_.assign(cell_head_.size(), -1);
  pair_i_.assign(n * 10, 0);
  pair_j_.assign(n * 10, 0);
  pair_gap_m_.assign(n * 10, 0.0);
  near_i_.assign(n * 10, 0);
  near_j_.assign(n * 10, 0);
  reach_m_.assign(n, 0.0);
  reach2_m2_.assign(n, 0.0);

  // Time step: a fraction of the Rayleigh time of the smallest (scaled) grain at the softened
  // modulus (PHYSICS.md §3; the same rule as the full engine).
  // A silica stand-in of scale k has radius x k and the clump's mass, so its density is / k^3.
  const double r_min = 0.5e-3 * sand.min_diameter_mm * s.particle_scale, k = s.silica_sphere_scale;
  volume_factor_[kSilica] = 1 / (k * k * k);
  const double E_soft = sand.youngs_modulus_Pa * s.stiffness_factor;
  double silica_density = sand.silica_density_kg_m3 / (k * k * k);
  grain_extent_max_m_ = d_max_m_;
  dimers_ = s.silica_dimer_length > 0;
  if (dimers_) {
    // A dimer of width k and length L (both / d_eq): spheres of diameter k d_eq, centres
    // (L - k) d_eq apart. Each sphere counts half the clump's volume (its full sphere's / 2k^3),
    // so the pair counts the clump's whatever their lens. Its Rayleigh time: a contact on
    // either sphere meets at least the body's effective mass along the normal,
    // 1 / (1/M + h^2 / I_perp) (the lever arm's part across n is at most h), with I_perp as
    // set in add_dimer; as a density over one sphere's volume that is rho / 2k^3 x 2 x that / M.
    dimer_half_sep_per_radius_ = (s.silica_dimer_length - k) / k;
    volume_factor_[kSilica] = 1 / (2 * k * k * k);
    const double h2 = dimer_half_sep_per_radius_ * dimer_half_sep_per_radius_;  // (h / r)^2
    const double m_eff_over_M = (0.4 + h2) / (0.4 + 2 * h2);
    silica_density = sand.silica_density_kg_m3 / (k * k * k) * m_eff_over_M;
    grain_extent_max_m_ = std::max(d_max_m_, s.silica_dimer_length * sand.max_diameter_mm * s.particle_scale * 1e-3);
  }
  dt_ = s.step_fraction *
        std::min(contact::rayleigh_time(r_min, sand.ceramsite_density_kg_m3, E_soft, sand.poisson_ratio),
                 contact::rayleigh_time(r_min * k, silica_density, E_soft, sand.poisson_ratio));
  // The feed's trials per step: its rate over the top band of the slot (the width across, the
  // slot less a largest grain along y, as feed() draws them).
  const double extent_mm = dimers_ ? grain_extent_max_m_ * 1e3 : d_max_mm;
  const double band_mm2 = s.width_mm * std::max(0.0, sand.slot_width_mm - extent_mm);
  feed_trials_per_step_ = s.feed_trials_per_mm2_us * band_mm2 * dt_ * 1e6;
  if (feed_trials_per_step_ > 64)
    throw std::invalid_argument("window settings: feed_trials_per_mm2_us = " + std::to_string(s.feed_trials_per_mm2_us) +
                                " gives more than 64 feed trials a step");
  // Pair laws: grain-grain (the same for both sands but for rolling friction, set per run) and
  // grain-steel.
  const double E = sand.youngs_modulus_Pa * s.stiffness_factor, nu = sand.poisson_ratio;
  grain_law_ = contact::make_pair_law(contact::effective_youngs_modulus(E, nu, E, nu),
                                      contact::effective_shear_modulus(E, nu, E, nu), sand.restitution,
                                      sand.sliding_friction, 0.0);
  const double Es = sand.steel_youngs_modulus_Pa, nus = sand.steel_poisson_ratio;
  steel_law_ = contact::make_pair_law(contact::effective_youngs_modulus(E, nu, Es, nus),
                                      contact::effective_shear_modulus(E, nu, Es, nus), sand.restitution,
                                      sand.steel_sliding_friction, 0.0);
}

double WindowDem::uniform() noexcept {
  const std::uint64_t u = splitmix64(random_key_ + random_counter_++);
  return double(u >> 11) * (1.0 / 9007199254740992.0);  // [0, 1)
}

double WindowDem::draw_diameter_m() noexcept {
  // Truncated normal by rejection from Box-Muller draws (deterministic sequence).
  const SandAndMachine& s = sand_;
  for (int tries = 0; tries < 64; ++tries) {
    const double u1 = std::max(uniform(), 1e-300), u2 = uniform();
    const double g = std::sqrt(-2 * std::log(u1)) * std::cos(2 * kPi * u2);
    const double d = s.mean_diameter_mm + s.sd_diameter_mm * g;
    if (d >= s.min_diameter_mm && d <= s.max_diameter_mm) return d * 1e-3 * settings_.particle_scale;
  }
  return s.mean_diameter_mm * 1e-3 * settings_.particle_scale;
}

int WindowDem::add_sphere(double x, double y, double z, double r, std::uint8_t material, std::uint8_t state) noexcept {
  if (count_ >= settings_.capacity) {
    overflow_ = true;
    return -1;
  }
  const int i = count_++;
  x_[i] = x; y_[i] = y; z_[i] = z;
  vx_[i] = vy_[i] = vz_[i] = wx_[i] = wy_[i] = wz_[i] = 0;
  fx_[i] = fy_[i] = fz_[i] = tx_[i] = ty_[i] = tz_[i] = 0;
  radius_[i] = r;
  material_[i] = material;
  state_[i] = state;
  body_[i] = kSingle;
  mass_[i] = inv_mass_[i] = inv_inertia_[i] = 0;
  if (state == kMobile) give_mass(i);
  for (int k = 0; k < kSlots; ++k) slot_partner_[std::size_t(i) * kSlots + k] = -1;
  for (int w = 0; w < kWalls; ++w) wall_used_[std::size_t(i) * kWalls + w] = 0;
  return i;
}

void WindowDem::give_mass(int i) noexcept {
  const double r = radius_[i];
  const double rho = material_[i] == kSilica ? sand_.silica_density_kg_m3 : sand_.ceramsite_density_kg_m3;
  const double m = rho * 4.0 / 3.0 * kPi * r * r * r * volume_factor_[material_[i]];
  mass_[i] = m;
  inv_mass_[i] = 1.0 / m;
  inv_inertia_[i] = 1.0 / (0.4 * m * r * r);
}

// Whether every sphere of the body at `first` (n spheres) lies at or above z_min: the pile is what
// lies in a layer's slab, not what sank into the layer under it (keep_pile, place_pile).
static bool body_above(const std::vector<double>& z, const std::vector<double>& r, int first, int n, double z_min) {
  for (int k = first; k < first + n; ++k)
    if (z[k] - r[k] < z_min) return false;
  return true;
}

int WindowDem::add_dimer(double x, double y, double z, double d, const double u[3]) noexcept {
  if (count_ + 2 > settings_.capacity) {
    overflow_ = true;
    return -1;
  }
  const double r = 0.5 * d * settings_.silica_sphere_scale, h = r * dimer_half_sep_per_radius_;
  const int a = add_sphere(wrapped_x(x + h * u[0], width_m_), y + h * u[1], z + h * u[2], r, kSilica, kMobile);
  const int b = add_sphere(wrapped_x(x - h * u[0], width_m_), y - h * u[1], z - h * u[2], r, kSilica, kMobile);
  const double M = mass_[a] + mass_[b];  // each sphere was given half the clump's mass
  // Inertia as of two equal spheres of half the mass each at +-h from the centre (the lens they
  // share is counted twice; the mass is right, its spread slightly too far out).
  const double I_axis = 0.4 * M * r * r, I_perp = M * (0.4 * r * r + h * h);
  mass_[a] = mass_[b] = M;
  inv_mass_[a] = inv_mass_[b] = 1 / M;
  inv_inertia_[a] = 1 / I_perp;
  inv_inertia_[b] = 1 / I_axis;
  body_[a] = kDimerLead;
  body_[b] = kDimerTail;
  return a;
}

// The rough floor's tile: grains of one diameter placed at random without overlap (random
// sequential adsorption) on the plane z = -h over [0, W) x [0, L), as sim/process/rough_floor
// does, to the coverage of the full engine's floor.
void WindowDem::make_floor_tile(double tile_length_m) noexcept {
  tile_count_ = 0;
  tile_length_m_ = tile_length_m;
  const double d = sand_.floor_grain_diameter_mm * 1e-3 * settings_.particle_scale, r = 0.5 * d;
  const double disc = kPi * r * r, area = width_m_ * tile_length_m;
  const int target = int(sand_.floor_coverage * area / disc);
  const int tile_cap = settings_.capacity / 4;
  int misses = 0;
  while (tile_count_ < std::min(target, tile_cap) && misses < 20000) {
    const double x = uniform() * width_m_, y = uniform() * tile_length_m;
    bool free = true;
    for (int k = 0; k < tile_count_ && free; ++k) {
      double dx = x - tile_x_[k];
      dx -= width_m_ * std::round(dx / width_m_);
      double dy = y - tile_y_[k];
      dy -= tile_length_m * std::round(dy / tile_length_m);
      free = dx * dx + dy * dy >= d * d;
    }
    if (!free) {
      ++misses;
      continue;
    }
    tile_x_[tile_count_] = x;
    tile_y_[tile_count_] = y;
    // Resting on the platform, which lies one floor grain below the slab (as in the full
    // engine, sim/process/recoater_layout.cpp: platform top at -h - d_floor): z relative to -h.
    tile_z_[tile_count_] = r - d;
    tile_r_[tile_count_] = r;
    tile_material_[tile_count_] = kCeramsite;
    ++tile_count_;
  }
}

// Substrate spheres from the tile, repeated along y, placed in order of y up to `y_to` (the
// window's front) as the window advances. The tile is sorted by y (sort_tile), so the next
// sphere to place is always tile_next_.
void WindowDem::place_substrate(double y_to) noexcept {
  if (tile_count_ == 0) return;
  while (next_tile_y_ + tile_y_[tile_next_] < y_to && !overflow_) {
    const int k = tile_next_;
    add_sphere(tile_x_[k], next_tile_y_ + tile_y_[k], -thickness_m_ + tile_z_[k], tile_r_[k], tile_material_[k],
               old_layer_wakes_ && in_old_slab(tile_z_[k]) ? kDormant : kSubstrate);
    if (++tile_next_ == tile_count_) {
      tile_next_ = 0;
      next_tile_y_ += tile_length_m_;
    }
  }
}

// At each list build, before the grid and the pairs are made from the states.
void WindowDem::wake_old_layer(double y_to) noexcept {
  for (int i = 0; i < count_; ++i)
    if (state_[i] == kDormant && y_[i] < y_to) {
      state_[i] = kMobile;
      give_mass(i);
    }
}

// Insertion sort of the tile by y: a few hundred spheres, once per run, no allocation.
void WindowDem::sort_tile() noexcept {
  for (int i = 1; i < tile_count_; ++i) {
    const double x = tile_x_[i], y = tile_y_[i], z = tile_z_[i], r = tile_r_[i];
    const std::uint8_t m = tile_material_[i];
    int j = i - 1;
    for (; j >= 0 && tile_y_[j] > y; --j) {
      tile_x_[j + 1] = tile_x_[j]; tile_y_[j + 1] = tile_y_[j]; tile_z_[j + 1] = tile_z_[j];
      tile_r_[j + 1] = tile_r_[j]; tile_material_[j + 1] = tile_material_[j];
    }
    tile_x_[j + 1] = x; tile_y_[j + 1] = y; tile_z_[j + 1] = z; tile_r_[j + 1] = r; tile_material_[j + 1] = m;
  }
  tile_next_ = 0;
}

void WindowDem::build_grid(double y_blade) noexcept {
  std::fill(cell_head_.begin(), cell_head_.end(), -1);
  std::fill(mobile_head_.begin(), mobile_head_.end(), -1);
  grid_y0_ = y_blade - behind_m_;
  for (int i = count_ - 1; i >= 0; --i) {  // backwards, so each cell lists ascending indices
    const int c = cell_index(x_[i], y_[i], z_[i]);
    cell_of_[i] = c;
    link_into_cell(i, c);
  }
}

// Every sphere is in its cell's list, a mobile one in its cell's mobile list too, both at the head
// (so the mobile list is the full one with the fixed spheres left out, in the same order).
void WindowDem::link_into_cell(int i, int c) noexcept {
  next_in_cell_[i] = cell_head_[c];
  cell_head_[c] = i;
  if (state_[i] == kMobile) {
    next_mobile_[i] = mobile_head_[c];
    mobile_head_[c] = i;
  }
}

int WindowDem::cell_index(double x, double y, double z) const noexcept {
  double xw = x - width_m_ * std::floor(x / width_m_);
  int cx = std::clamp(int(xw / cell_x_m_), 0, cells_x_ - 1);
  int cy = std::clamp(int(std::floor((y - grid_y0_) / cell_m_)), 0, cells_y_ - 1);
  int cz = std::clamp(int(std::floor((z - bottom_m_) / cell_m_)), 0, cells_z_ - 1);
  return (cz * cells_y_ + cy) * cells_x_ + cx;
}

bool WindowDem::overlaps_any(double x, double y, double z, double r) const noexcept {
  const int c = cell_index(x, y, z);
  const int cx = c % cells_x_, cy = (c / cells_x_) % cells_y_, cz = c / (cells_x_ * cells_y_);
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = (cells_x_ == 1 ? 0 : -1); dx <= (cells_x_ == 1 ? 0 : 1); ++dx) {
        const int nz = cz + dz, ny = cy + dy;
        if (nz < 0 || nz >= cells_z_ || ny < 0 || ny >= cells_y_) continue;
        const int nx = (cx + dx + cells_x_) % cells_x_;
        for (int j = cell_head_[(nz * cells_y_ + ny) * cells_x_ + nx]; j >= 0; j = next_in_cell_[j]) {
          const double ddx = nearest_image(x - x_[j], width_m_);
          const double ddy = y - y_[j], ddz = z - z_[j], rr = r + radius_[j];
          if (ddx * ddx + ddy * ddy + ddz * ddz < rr * rr) return true;
        }
      }
  return false;
}

// The hopper keeps sand over its slot: a few trial positions in the top band of the feed column
// per call; a grain goes in where it overlaps nothing, falling at the pour speed. Grains inserted
// this call are checked against each other too (they enter the grid at once).
void WindowDem::feed(double y_front, double vy_recoater) noexcept {
  const double d_max = d_max_m_, extent = grain_extent_max_m_;
  const double y0 = y_front + 0.5 * extent, y1 = y_front + sand_.slot_width_mm * 1e-3 - 0.5 * extent;
  const double z_top = (sand_.slot_height_mm + settings_.feed_height_mm) * 1e-3;
  // Trials at a fixed rate in time and over the band's area (feed_trials_per_mm2_us), owed since
  // the last call: the sand fed does not depend on how often the contact list is rebuilt (it
  // did until model version 3, 8 trials a rebuild), nor on the time step or the width.
  const int trials = int(feed_trials_owed_);
  feed_trials_owed_ -= trials;
  for (int trial = 0; trial < trials; ++trial) {
    const double d = draw_diameter_m();
    double r = 0.5 * d;
    const double x = uniform() * width_m_, y = y0 + uniform() * (y1 - y0), z_draw = uniform();
    double z = z_top - r - z_draw * 0.5 * d_max;
    const std::uint8_t mat = uniform() < silica_number_fraction_ ? kSilica : kCeramsite;
    int first = -1, n = 1;
    if (mat == kSilica && dimers_) {
      // A dimer at a random orientation (uniform on the sphere of directions), its top as deep
      // in the band as a sphere's would be.
      const double cos_t = 2 * uniform() - 1, phi = 2 * kPi * uniform(), sin_t = std::sqrt(1 - cos_t * cos_t);
      const double u[3] = {sin_t * std::cos(phi), sin_t * std::sin(phi), cos_t};
      const double rs = r * settings_.silica_sphere_scale, h = rs * dimer_half_sep_per_radius_;
      z = z_top - (rs + h * std::abs(cos_t)) - z_draw * 0.5 * d_max;
      const double xa = wrapped_x(x + h * u[0], width_m_), xb = wrapped_x(x - h * u[0], width_m_);  // as add_dimer places them
      if (overlaps_any(xa, y + h * u[1], z + h * u[2], rs) || overlaps_any(xb, y - h * u[1], z - h * u[2], rs)) continue;
      first = add_dimer(x, y, z, d, u);
      n = 2;
    } else {
      if (mat == kSilica) r *= settings_.silica_sphere_scale;
      if (overlaps_any(x, y, z, r)) continue;
      first = add_sphere(x, y, z, r, mat, kMobile);
    }
    if (first < 0) return;
    for (int i = first; i < first + n; ++i) {
      vy_[i] = vy_recoater;
      vz_[i] = -kPourSpeed_m_s;
      const int c = cell_index(x_[i], y_[i], z_[i]);
      cell_of_[i] = c;
      link_into_cell(i, c);
    }
  }
}

// Each pair is found once: a sphere's own cell gives the partners of higher index, and of the
// neighbour cells only the "forward" half (dz > 0, or dz = 0 and dy > 0, or dz = dy = 0 and
// dx > 0) is searched, with every sphere in it (the usual half-shell stencil, e.g. Allen &
// Tildesley 2017, §5.3.2). Pairs are stored lower index first, the order the springs use.
// Two fixed spheres exert nothing on each other and are not listed: from a fixed sphere only the
// cells' mobile lists are searched (the full lists less the fixed, in the same order, so the
// pairs come out as they did when the fixed were searched and skipped).
void WindowDem::find_pairs() noexcept {
  pairs_ = 0;
  near_pairs_ = 0;
  near_stale_ = true;  // none selected yet
  for (int i = 0; i < count_; ++i) {
    built_x_[i] = x_[i];
    built_y_[i] = y_[i];
    built_z_[i] = z_[i];
  }
  max_move2_ = second_move2_ = 0;
  const int cap = int(pair_i_.size());
  const int dx_lo = cells_x_ == 1 ? 0 : -1, dx_hi = cells_x_ == 1 ? 0 : 1;
  for (int i = 0; i < count_; ++i) {
    const int c = cell_of_[i];
    const int cx = c % cells_x_, cy = (c / cells_x_) % cells_y_, cz = c / (cells_x_ * cells_y_);
    const bool fixed_i = state_[i] != kMobile;
    const int* head = fixed_i ? mobile_head_.data() : cell_head_.data();
    const int* next = fixed_i ? next_mobile_.data() : next_in_cell_.data();
    const double xi = x_[i], yi = y_[i], zi = z_[i], ri = radius_[i] + skin_m_;
    for (int dz = 0; dz <= 1; ++dz) {
      const int nz = cz + dz;
      if (nz >= cells_z_) continue;
      for (int dy = (dz == 0 ? 0 : -1); dy <= 1; ++dy) {
        const int ny = cy + dy;
        if (ny < 0 || ny >= cells_y_) continue;
        for (int dx = (dz == 0 && dy == 0 ? 0 : dx_lo); dx <= dx_hi; ++dx) {
          const bool own_cell = dz == 0 && dy == 0 && dx == 0;
          const int nx = (cx + dx + cells_x_) % cells_x_;
          for (int j = head[(nz * cells_y_ + ny) * cells_x_ + nx]; j >= 0; j = next[j]) {
            if (own_cell && j <= i) continue;
            const double ddx = nearest_image(xi - x_[j], width_m_);
            const double ddy = yi - y_[j], ddz = zi - z_[j], rr = ri + radius_[j];
            const double d2 = ddx * ddx + ddy * ddy + ddz * ddz;
            if (d2 >= rr * rr) continue;
            const int lo = std::min(i, j), hi = std::max(i, j);
            if (hi == lo + 1 && body_[lo] == kDimerLead) continue;  // a dimer's own two spheres
            if (pairs_ >= cap) {
              overflow_ = true;
              return;
            }
            pair_i_[pairs_] = lo;
            pair_j_[pairs_] = hi;
            pair_gap_m_[pairs_] = std::sqrt(d2) - (rr - skin_m_);
            ++pairs_;
          }
        }
      }
    }
  }
}

// Slot of the tangential spring of pair (i, j), i < j: the one that was in contact last step,
// or a free one claimed (zeroed). A slot not touched last step is free: its contact ended (so
// no per-step clearing pass is needed). (Keeping each listed pair's last slot to try before the
// scan cost 3.7 % more instructions a layer than the scan, which mostly ends in a slot or two.)
double* WindowDem::pair_spring(int i, int j) noexcept {
  const std::size_t base = std::size_t(i) * kSlots;
  int free_slot = -1;
  for (int k = 0; k < kSlots; ++k) {
    const int p = slot_partner_[base + k];
    const bool live = p >= 0 && slot_stamp_[base + k] + 1 >= step_;
    if (live && p == j) {
      slot_stamp_[base + k] = step_;
      return &slot_xi_[(base + k) * 3];
    }
    if (!live && free_slot < 0) free_slot = k;
  }
  if (free_slot < 0) {
    overflow_ = true;  // more than kSlots contacts on one sphere: reported as a capacity error
    return nullptr;
  }
  slot_partner_[base + free_slot] = j;
  slot_stamp_[base + free_slot] = step_;
  double* xi = &slot_xi_[(base + free_slot) * 3];
  xi[0] = xi[1] = xi[2] = 0;
  return xi;
}

// (dy, dz) from wall w's closest point to sphere i's centre.
inline void WindowDem::wall_offset(int i, int w, const Recoater& rc, double& dy, double& dz) const noexcept {
  const double edge = 0;  // the blade's lower edge
  if (w == kBlade) {
    blade_offset(y_[i], z_[i], rc.y_front - sand_.blade_thickness_mm * 1e-3, rc.y_front, edge, dy, dz);
  } else if (w == kFrontWall) {
    plate_offset(y_[i], z_[i], rc.y_front + sand_.slot_width_mm * 1e-3, sand_.slot_height_mm * 1e-3, dy, dz);
  } else {
    dy = 0;
    dz = z_[i] - platform_z_;
  }
}

// Which walls each mobile sphere may touch before the list is built again: those closer than
// its radius plus the margin, its own move (under the skin: list_may_miss_contact) and the
// walls' (wall_margin_m_). A wall skipped is one the sphere is apart from, as the full test would
// find: the same forces, the same bits.
void WindowDem::mark_near_walls(const Recoater& rc) noexcept {
  for (int i = 0; i < count_; ++i) {
    std::uint8_t mask = 0;
    if (state_[i] == kMobile) {
      const double reach = radius_[i] + wall_margin_m_;
      for (int w = 0; w < kWalls; ++w) {
        double dy = 0, dz = 0;
        wall_offset(i, w, rc, dy, dz);
        if (dy * dy + dz * dz < reach * reach) mask |= std::uint8_t(1u << w);
      }
    }
    near_walls_[i] = mask;
  }
}

// The listed pairs that can touch until some sphere moves beyond its reach: a sphere's reach is
// its move since the build plus a margin (an eighth of the skin, so that a selection lasts a few
// steps); a pair whose gap at the build is larger than its two spheres' reaches cannot touch
// before then. A pair is left out only when apart by more than 1e-12 m beyond that, far above the
// rounding of the distances (about 1e-19 m), so the force loop skips only pairs it would have
// found apart: the same bits as looking at every listed pair.
void WindowDem::select_near_pairs() noexcept {
  const double margin = 0.125 * skin_m_;
  for (int i = 0; i < count_; ++i) {
    const double mx = nearest_image(x_[i] - built_x_[i], width_m_);
    const double my = y_[i] - built_y_[i], mz = z_[i] - built_z_[i];
    const double reach = std::sqrt(mx * mx + my * my + mz * mz) + margin;
    reach_m_[i] = reach;
    reach2_m2_[i] = reach * reach;
  }
  int n = 0;
  for (int k = 0; k < pairs_; ++k) {
    const int i = pair_i_[k], j = pair_j_[k];
    near_i_[n] = i;
    near_j_[n] = j;
    n += pair_gap_m_[k] <= reach_m_[i] + reach_m_[j] + 1e-12;
  }
  near_pairs_ = n;
  near_stale_ = false;
}

// The near list is the pair list less the skipped, in order: walk both.
void WindowDem::audit_near_pairs() noexcept {
  int p = 0;
  for (int k = 0; k < pairs_; ++k) {
    const int i = pair_i_[k], j = pair_j_[k];
    if (p < near_pairs_ && near_i_[p] == i && near_j_[p] == j) {
      ++p;
      continue;
    }
    ++near_audit_.skipped;
    const double dx = nearest_image(x_[j] - x_[i], width_m_), dy = y_[j] - y_[i], dz = z_[j] - z_[i];
    const double rr = radius_[i] + radius_[j];
    if (dx * dx + dy * dy + dz * dz < rr * rr) ++near_audit_.touching;
  }
}

void WindowDem::compute_forces(const Recoater& rc, double dt) noexcept {
  const double g = sand_.gravity_m_s2;
  for (int i = 0; i < count_; ++i) {
    fx_[i] = fy_[i] = tx_[i] = ty_[i] = tz_[i] = 0;
    fz_[i] = -g * mass_[i];
  }

  // Sphere-sphere contacts, among the pairs that can touch (select_near_pairs).
  if (near_stale_) select_near_pairs();
  if (audit_near_pairs_) audit_near_pairs();
  for (int k = 0; k < near_pairs_; ++k) {
    const int i = near_i_[k], j = near_j_[k];
    const double dx = nearest_image(x_[j] - x_[i], width_m_);
    const V3 d(dx, y_[j] - y_[i], z_[j] - z_[i]);
    const double ri = radius_[i], rj = radius_[j];
    // Most listed pairs are within the skin but apart: test before taking the square root.
    const double dist2 = d.squaredNorm();
    if (dist2 >= (ri + rj) * (ri + rj) || dist2 <= 0) continue;
    const double dist = std::sqrt(dist2);
    const double overlap = ri + rj - dist;
    const V3 n = d * (1.0 / dist);  // from i to j
    const V3 wi(wx_[i], wy_[i], wz_[i]), wj(wx_[j], wy_[j], wz_[j]);
    const V3 vi(vx_[i], vy_[i], vz_[i]), vj(vx_[j], vy_[j], vz_[j]);
    // Velocity of i relative to j at the contact point.
    const V3 v_rel = (vi + wi.cross(ri * n)) - (vj + wj.cross(-rj * n));
    const double mi = mass_[i], mj = mass_[j];  // 0 for a fixed sphere
    const double m_eff = (mi > 0 && mj > 0) ? mi * mj / (mi + mj) : std::max(mi, mj);
    const double r_eff = ri * rj / (ri + rj);
    double* xi_p = pair_spring(i, j);
    if (!xi_p) return;
    V3 xi(xi_p[0], xi_p[1], xi_p[2]);
    const auto cf = contact::hertz_mindlin(grain_law_, r_eff, m_eff, n, overlap, v_rel, xi, dt);
    xi_p[0] = xi.x(); xi_p[1] = xi.y(); xi_p[2] = xi.z();
    const V3& F = cf.force_on_a;  // on i
    const V3 Ti = (ri * n).cross(F), Tj = (-rj * n).cross(-F);
    const double mu_r = 0.5 * (rolling_[material_[i]] + rolling_[material_[j]]);
    const auto roll = contact::RelativeVelocityTorque::torques(mu_r, cf.normal_force_N, r_eff, wi, wj);
    fx_[i] += F.x(); fy_[i] += F.y(); fz_[i] += F.z();
    fx_[j] -= F.x(); fy_[j] -= F.y(); fz_[j] -= F.z();
    tx_[i] += Ti.x() + roll.on_a.x(); ty_[i] += Ti.y() + roll.on_a.y(); tz_[i] += Ti.z() + roll.on_a.z();
    tx_[j] += Tj.x() + roll.on_b.x(); ty_[j] += Tj.y() + roll.on_b.y(); tz_[j] += Tj.z() + roll.on_b.z();
  }

  // Machine walls: the blade, the hopper's front wall, the platform. The walls move (the pass
  // and the vibration) along y only; they do not spin. Only the walls a sphere was near at the
  // list's build are tried (mark_near_walls): the others cannot reach it before the next build.
  for (int i = 0; i < count_; ++i) {
    // (A sphere frozen since the build, by the retire at a segment's end, keeps its mask.)
    if (state_[i] != kMobile || near_walls_[i] == 0) continue;
    const double r = radius_[i];
    const double m = mass_[i];
    for (int w = 0; w < kWalls; ++w) {
      if (!(near_walls_[i] & (1u << w))) continue;
      double dy = 0, dz = 0;
      wall_offset(i, w, rc, dy, dz);
      V3 wall_v(0, 0, 0);
      if (w != kPlatform) wall_v.y() = rc.vy;
      const contact::PairLaw<double>* law = &steel_law_;
      const std::size_t ws = std::size_t(i) * kWalls + w;
      const double dist2 = dy * dy + dz * dz;
      if (dist2 >= r * r || dist2 <= 0) {  // apart (most spheres, most walls): no square root
        wall_used_[ws] = 0;
        continue;
      }
      const double dist = std::sqrt(dist2);
      const double overlap = r - dist;
      const V3 n(0, -dy / dist, -dz / dist);  // from the sphere towards the wall
      const V3 wi(wx_[i], wy_[i], wz_[i]), vi(vx_[i], vy_[i], vz_[i]);
      const V3 v_rel = vi + wi.cross(r * n) - wall_v;
      double* xi_p = &wall_xi_[ws * 3];
      if (!wall_used_[ws]) xi_p[0] = xi_p[1] = xi_p[2] = 0;
      wall_used_[ws] = 1;
      V3 xi(xi_p[0], xi_p[1], xi_p[2]);
      const auto cf = contact::hertz_mindlin(*law, r, m, n, overlap, v_rel, xi, dt);
      xi_p[0] = xi.x(); xi_p[1] = xi.y(); xi_p[2] = xi.z();
      const V3& F = cf.force_on_a;
      const V3 T = (r * n).cross(F);
      const auto roll =
          contact::RelativeVelocityTorque::torques(rolling_[material_[i]], cf.normal_force_N, r, wi, V3(0, 0, 0));
      fx_[i] += F.x(); fy_[i] += F.y(); fz_[i] += F.z();
      tx_[i] += T.x() + roll.on_a.x(); ty_[i] += T.y() + roll.on_a.y(); tz_[i] += T.z() + roll.on_a.z();
    }
  }
}

// Symplectic Euler (velocity first, then position): stable for the spring-dashpot contacts at
// a fraction of the Rayleigh time, one force evaluation per step.
void WindowDem::integrate(double dt) noexcept {
  for (int i = 0; i < count_; ++i) {
    const double im = inv_mass_[i];
    if (im == 0) continue;
    if (body_[i] == kSingle) {
      vx_[i] += fx_[i] * im * dt; vy_[i] += fy_[i] * im * dt; vz_[i] += fz_[i] * im * dt;
      const double ii = inv_inertia_[i];
      wx_[i] += tx_[i] * ii * dt; wy_[i] += ty_[i] * ii * dt; wz_[i] += tz_[i] * ii * dt;
      x_[i] += vx_[i] * dt; y_[i] += vy_[i] * dt; z_[i] += vz_[i] * dt;
      if (x_[i] < 0) x_[i] += width_m_;
      else if (x_[i] >= width_m_) x_[i] -= width_m_;
    } else if (body_[i] == kDimerLead) {
      integrate_dimer(i, dt);  // moves its tail, i + 1, too; the tail's moves are noted next
    }
    const double mx = nearest_image(x_[i] - built_x_[i], width_m_);
    const double my = y_[i] - built_y_[i], mz = z_[i] - built_z_[i];
    const double move2 = mx * mx + my * my + mz * mz;
    if (move2 > reach2_m2_[i]) near_stale_ = true;
    if (move2 > second_move2_) {
      if (move2 > max_move2_) {
        second_move2_ = max_move2_;
        max_move2_ = move2;
      } else {
        second_move2_ = move2;
      }
    }
    if (!(std::isfinite(vx_[i]) && std::isfinite(vy_[i]) && std::isfinite(vz_[i]))) diverged_ = true;
  }
}

// A dimer as one rigid body (rigid_dimer.hpp), from its two spheres' forces and torques; then
// the two spheres' places and velocities are set from the body's.
void WindowDem::integrate_dimer(int a, double dt) noexcept {
  const int b = a + 1;
  const double M = mass_[a];
  // Each sphere's weight was put in as -g M (mass_ is the body's): the body's is once that.
  const V3 fa(fx_[a], fy_[a], fz_[a]), fb(fx_[b], fy_[b], fz_[b]);
  const V3 F = fa + fb + V3(0, 0, sand_.gravity_m_s2 * M);
  const V3 e(nearest_image(x_[a] - x_[b], width_m_), y_[a] - y_[b], z_[a] - z_[b]);
  const double h = radius_[a] * dimer_half_sep_per_radius_;
  RigidDimerState body{V3(x_[b], y_[b], z_[b]) + 0.5 * e,
                       0.5 * (V3(vx_[a], vy_[a], vz_[a]) + V3(vx_[b], vy_[b], vz_[b])),
                       V3(wx_[a], wy_[a], wz_[a]), e.normalized()};
  // Torque about the centre: the spheres' own (contact torques about their centres) and the
  // moments of their forces at the arms +- h u.
  const V3 T = V3(tx_[a] + tx_[b], ty_[a] + ty_[b], tz_[a] + tz_[b]) + h * body.axis.cross(fa - fb);
  step_rigid_dimer(body, F, T, inv_mass_[a], inv_inertia_[a], inv_inertia_[b], dt);
  const V3& c = body.centre;
  const V3 arm = h * body.axis, spin = body.angular_velocity.cross(arm);
  x_[a] = wrapped_x(c.x() + arm.x(), width_m_); y_[a] = c.y() + arm.y(); z_[a] = c.z() + arm.z();
  x_[b] = wrapped_x(c.x() - arm.x(), width_m_); y_[b] = c.y() - arm.y(); z_[b] = c.z() - arm.z();
  const V3& vc = body.velocity;
  vx_[a] = vc.x() + spin.x(); vy_[a] = vc.y() + spin.y(); vz_[a] = vc.z() + spin.z();
  vx_[b] = vc.x() - spin.x(); vy_[b] = vc.y() - spin.y(); vz_[b] = vc.z() - spin.z();
  const V3& w = body.angular_velocity;
  wx_[a] = wx_[b] = w.x(); wy_[a] = wy_[b] = w.y(); wz_[a] = wz_[b] = w.z();
}

double WindowDem::dimer_separation_error() const noexcept {
  double worst = 0;
  for (int i = 0; i + 1 < count_; ++i) {
    if (body_[i] != kDimerLead || state_[i] != kMobile) continue;
    const double dx = nearest_image(x_[i] - x_[i + 1], width_m_), dy = y_[i] - y_[i + 1], dz = z_[i] - z_[i + 1];
    const double set = 2 * radius_[i] * dimer_half_sep_per_radius_;
    worst = std::max(worst, std::abs(std::sqrt(dx * dx + dy * dy + dz * dz) - set) / set);
  }
  return worst;
}

int WindowDem::dimers() const noexcept {
  int n = 0;
  for (int i = 0; i < count_; ++i) n += body_[i] == kDimerLead;
  return n;
}

// Grains far enough behind the blade stop moving (frozen); further back they are measured
// (their volume in the layer's slab goes to the bin of their centre) and dropped. The survivors
// keep their order, and the contact springs are renumbered with them.
double WindowDem::freeze_line_y() const noexcept {
  const double y_back = cruise_y_ - sand_.blade_thickness_mm * 1e-3;  // the blade's back face
  return y_back - active_m_;
}

double WindowDem::drop_line_y() const noexcept { return freeze_line_y() - settings_.frozen_behind_mm * 1e-3; }

void WindowDem::retire(bool measuring) noexcept {
  const double freeze_y = freeze_line_y();
  const double drop_y = drop_line_y();
  const double bin_m = settings_.bin_mm * 1e-3;
  const double lost_y = grid_y0_ + (cells_y_ - 1) * cell_m_;
  int kept = 0;
  for (int i = 0; i < count_;) {
    // A dimer is retired as one body, by its centre: both its spheres or neither.
    const int n = body_[i] == kDimerLead ? 2 : 1;
    const double y = n == 1 ? y_[i] : 0.5 * (y_[i] + y_[i + 1]);
    const bool ahead_lost = y > lost_y;
    if (state_[i] == kMobile && y > pile_drop_y_ && !ahead_lost) {
      for (int k = i; k < i + n; ++k) remap_[k] = -1;  // the pile after the last bin (drop_pile_after_mm): not measured
      i += n;
      continue;
    }
    if (y < drop_y || ahead_lost) {
      if (ahead_lost) ++lost_ahead_;
      if (measuring && !ahead_lost && y >= measure_y0_) {
        const int b = int((y - measure_y0_) / bin_m);
        if (b < bins_in_segment_) {
          for (int k = i; k < i + n; ++k) {
            // A silica stand-in counts its clump's volume: its sphere's slab volume / k^3 (a
            // dimer's sphere, / 2k^3; for a grain cut by the slab's faces, an approximation of
            // the clump's own slab volume).
            bin_volume_m3_[std::size_t(bin_base_ + b)] +=
                sphere_slab_volume(radius_[k], z_[k], -thickness_m_, 0.0) * volume_factor_[material_[k]];
            // The next layer's substrate: what reaches into this layer's slab or lies within a
            // grain of its bottom (so an empty layer still leaves the layer below it).
            if (record_deposit_ && z_[k] + radius_[k] > -thickness_m_ - d_max_m_ && deposit_count_ < settings_.capacity / 4) {
              const int q = deposit_count_++;
              deposit_x_[q] = x_[k];
              deposit_y_[q] = y_[k] - measure_y0_;
              deposit_z_[q] = z_[k];  // relative to the slab's top (the blade's edge, z = 0)
              deposit_r_[q] = radius_[k];
              deposit_material_[q] = material_[k];
            }
          }
        }
      }
      for (int k = i; k < i + n; ++k) remap_[k] = -1;
      i += n;
      continue;
    }
    for (int k = i; k < i + n; ++k) {
      if (state_[k] == kMobile && y < freeze_y) {
        state_[k] = kFrozen;
        mass_[k] = inv_mass_[k] = inv_inertia_[k] = 0;
        vx_[k] = vy_[k] = vz_[k] = wx_[k] = wy_[k] = wz_[k] = 0;
      }
      remap_[k] = kept++;
    }
    i += n;
  }
  if (kept == count_) return;
  list_valid_ = false;  // indices changed
  for (int i = 0; i < count_; ++i) {
    const int t = remap_[i];
    if (t < 0) continue;
    if (t != i) {
      x_[t] = x_[i]; y_[t] = y_[i]; z_[t] = z_[i];
      vx_[t] = vx_[i]; vy_[t] = vy_[i]; vz_[t] = vz_[i];
      wx_[t] = wx_[i]; wy_[t] = wy_[i]; wz_[t] = wz_[i];
      radius_[t] = radius_[i]; mass_[t] = mass_[i]; inv_mass_[t] = inv_mass_[i]; inv_inertia_[t] = inv_inertia_[i];
      material_[t] = material_[i]; state_[t] = state_[i]; body_[t] = body_[i];
      std::memcpy(&wall_used_[std::size_t(t) * kWalls], &wall_used_[std::size_t(i) * kWalls], kWalls);
      std::memcpy(&wall_xi_[std::size_t(t) * kWalls * 3], &wall_xi_[std::size_t(i) * kWalls * 3],
                  sizeof(double) * kWalls * 3);
    }
    // Springs: renumber partners (order is kept, so partner > owner still holds), drop the gone.
    for (int k = 0; k < kSlots; ++k) {
      const int p = slot_partner_[std::size_t(i) * kSlots + k];
      const int np = p >= 0 ? remap_[p] : -1;
      slot_partner_[std::size_t(t) * kSlots + k] = np;
      slot_stamp_[std::size_t(t) * kSlots + k] = slot_stamp_[std::size_t(i) * kSlots + k];
      if (t != i)
        std::memcpy(&slot_xi_[(std::size_t(t) * kSlots + k) * 3], &slot_xi_[(std::size_t(i) * kSlots + k) * 3],
                    sizeof(double) * 3);
    }
  }
  count_ = kept;
}

void WindowDem::adopt_deposit(const WindowDem& other) noexcept {
  // The first n entries of an array, into this core's (sized at construction: no allocation).
  auto copy = [&](auto array, int n) { std::copy_n((other.*array).begin(), n, (this->*array).begin()); };
  const int n = std::min(other.deposit_count_, settings_.capacity / 4);
  for (auto a : {&WindowDem::deposit_x_, &WindowDem::deposit_y_, &WindowDem::deposit_z_, &WindowDem::deposit_r_})
    copy(a, n);
  copy(&WindowDem::deposit_material_, n);
  deposit_count_ = n;
  deposit_length_m_ = other.deposit_length_m_;
  previous_thickness_m_ = other.previous_thickness_m_;
  have_previous_deposit_ = other.have_previous_deposit_;
  // And the pile it left (carry_pile), so that the next layer starts as the other's would.
  const int m = std::min(other.pile_count_, settings_.capacity / 2);
  for (auto a : {&WindowDem::pile_x_, &WindowDem::pile_y_, &WindowDem::pile_z_, &WindowDem::pile_vx_,
                 &WindowDem::pile_vy_, &WindowDem::pile_vz_, &WindowDem::pile_wx_, &WindowDem::pile_wy_,
                 &WindowDem::pile_wz_, &WindowDem::pile_radius_, &WindowDem::pile_mass_, &WindowDem::pile_inv_mass_,
                 &WindowDem::pile_inv_inertia_})
    copy(a, m);
  copy(&WindowDem::pile_material_, m);
  copy(&WindowDem::pile_body_, m);
  pile_count_ = m;
  pile_silica_mass_fraction_ = other.pile_silica_mass_fraction_;
  pile_segment_ = other.pile_segment_;
  pile_thickness_mm_ = other.pile_thickness_mm_;
  have_pile_ = other.have_pile_ && m == other.pile_count_;
}

bool WindowDem::wakes_old_layer(const LayerCommands& c) const noexcept {
  // The old layer is kept as spheres, not bodies, so with dimers it stays fixed: a dimer's two
  // overlapping spheres woken apart would fly apart.
  return c.substrate == Substrate::previous_layer && have_previous_deposit_ && settings_.old_layer_mobile_ahead_mm >= 0 &&
         !dimers_;
}

bool WindowDem::will_carry_pile(const LayerCommands& c) const noexcept {
  return settings_.carry_pile > 0 && have_pile_ && c.silica_mass_fraction == pile_silica_mass_fraction_ &&
         !(settings_.cold_after_change > 0 && pile_laid_under_other_commands(c));
}

bool WindowDem::pile_laid_under_other_commands(const LayerCommands& c) const noexcept {
  const CommandSegment& g = c.segments[0];
  return g.speed_mm_s != pile_segment_.speed_mm_s || g.frequency_Hz != pile_segment_.frequency_Hz ||
         g.amplitude_mm != pile_segment_.amplitude_mm || c.thickness_mm != pile_thickness_mm_;
}

bool WindowDem::keep_pile(double y_from, double y_blade, double vy_blade) noexcept {
  pile_count_ = 0;
  const int room = settings_.capacity / 2;
  for (int i = 0; i < count_;) {
    const int n = body_[i] == kDimerLead ? 2 : 1;
    const double y = n == 1 ? y_[i] : 0.5 * (y_[i] + y_[i + 1]);  // a dimer by its centre, as retire()
    // Only what lies in this layer's slab is pile: not the old layer's grains the pass has woken
    // (old_layer_mobile_ahead_mm) and left where they lay, nor a grain sunk into the layer under.
    if (state_[i] == kMobile && y > y_from && body_above(z_, radius_, i, n, -thickness_m_)) {
      if (pile_count_ + n > room) {
        pile_count_ = 0;
        return false;
      }
      for (int k = i; k < i + n; ++k) {
        const int q = pile_count_++;
        pile_x_[q] = x_[k]; pile_y_[q] = y_[k] - y_blade; pile_z_[q] = z_[k];
        pile_vx_[q] = vx_[k]; pile_vy_[q] = vy_[k] - vy_blade; pile_vz_[q] = vz_[k];
        pile_wx_[q] = wx_[k]; pile_wy_[q] = wy_[k]; pile_wz_[q] = wz_[k];
        pile_radius_[q] = radius_[k]; pile_mass_[q] = mass_[k];
        pile_inv_mass_[q] = inv_mass_[k]; pile_inv_inertia_[q] = inv_inertia_[k];
        pile_material_[q] = material_[k]; pile_body_[q] = body_[k];
      }
    }
    i += n;
  }
  return true;
}

int WindowDem::place_pile(double vy_blade) noexcept {
  // The blade's front face is at y = 0 when a run starts (cruise 0, the vibration's sine 0).
  // Springs start afresh: the carried contacts find their overlaps again in the first steps.
  int placed = 0;
  for (int q = 0; q < pile_count_;) {
    const int n = pile_body_[q] == kDimerLead ? 2 : 1;
    if (!body_above(pile_z_, pile_radius_, q, n, -thickness_m_)) {  // below this layer's slab top (a thinner layer)
      q += n;
      continue;
    }
    if (count_ + n > settings_.capacity) {
      overflow_ = true;
      return placed;
    }
    for (int k = q; k < q + n; ++k) {
      const int i = count_++;
      x_[i] = pile_x_[k]; y_[i] = pile_y_[k]; z_[i] = pile_z_[k];
      vx_[i] = pile_vx_[k]; vy_[i] = pile_vy_[k] + vy_blade; vz_[i] = pile_vz_[k];
      wx_[i] = pile_wx_[k]; wy_[i] = pile_wy_[k]; wz_[i] = pile_wz_[k];
      fx_[i] = fy_[i] = fz_[i] = tx_[i] = ty_[i] = tz_[i] = 0;
      radius_[i] = pile_radius_[k]; mass_[i] = pile_mass_[k];
      inv_mass_[i] = pile_inv_mass_[k]; inv_inertia_[i] = pile_inv_inertia_[k];
      material_[i] = pile_material_[k];
      state_[i] = kMobile;
      body_[i] = pile_body_[k];
      for (int s = 0; s < kSlots; ++s) slot_partner_[std::size_t(i) * kSlots + s] = -1;
      for (int w = 0; w < kWalls; ++w) wall_used_[std::size_t(i) * kWalls + w] = 0;
      ++placed;
    }
    q += n;
  }
  return placed;
}

double WindowDem::estimated_particle_steps(const LayerCommands& c, bool short_cold_start) const noexcept {
  // Mobile grains: the feed column, the pile and the active stretch behind the blade, at a
  // loose solid fraction of 0.5; steps: the prefeed and each segment's travel (warm-up, the
  // measured stretch, and the active and frozen stretches the drop line must cross after it).
  const double d = sand_.mean_diameter_mm * settings_.particle_scale;
  const double grain_mm3 = kPi / 6 * d * d * d;
  const double h = c.thickness_mm;
  // A silica dimer is two spheres to step.
  const double spheres_per_grain = dimers_ ? 1 + silica_number_fraction(sand_, c.silica_mass_fraction) : 1.0;
  // The old layer's grains that turn mobile (old_layer_mobile_ahead_mm), per mm of travel: its
  // deposit's spheres centred in its slab, over the deposit's length.
  double old_layer_per_mm = 0;
  const double wake_mm = std::max(settings_.old_layer_mobile_ahead_mm, 0.0);
  if (wakes_old_layer(c) && deposit_length_m_ > 0) {
    int n = 0;
    for (int k = 0; k < deposit_count_; ++k) n += in_old_slab(deposit_z_[k]) ? 1 : 0;
    old_layer_per_mm = n / (deposit_length_m_ * 1e3);
  }
  auto grains = [&](double active_mm) {
    const double volume_mm3 = settings_.width_mm *
                              (sand_.slot_width_mm * (sand_.slot_height_mm + settings_.feed_height_mm) +
                               1.5 * (sand_.slot_height_mm + h) + active_mm * h);
    return 0.5 * volume_mm3 / grain_mm3 + old_layer_per_mm * (wake_mm + active_mm);
  };
  // A warm start has no prefeed and the segment's warm-up; a cold one the prefeed and the cold
  // warm-up (carry_pile).
  const bool warm = will_carry_pile(c);
  double particle_seconds = warm ? 0.0 : grains(0.0) * settings_.prefeed_s;
  for (int s = 0; s < c.segment_count; ++s) {
    const double warmup_mm = s == 0 && !warm && !short_cold_start && settings_.cold_warmup_mm >= 0
                                 ? settings_.cold_warmup_mm
                                 : settings_.warmup_mm;
    const double v = std::max(c.segments[s].speed_mm_s, 1.0);
    const double active_mm = 1e3 * active_stretch_m(v);
    const double run_on_mm = active_mm + settings_.frozen_behind_mm;
    // The last segment's pile is dropped drop_pile_after_mm into the run-on; the sand behind the
    // blade (the active stretch) is what is left to step.
    const double with_pile_mm = s == c.segment_count - 1 && settings_.drop_pile_after_mm >= 0
                                    ? std::min(run_on_mm, settings_.drop_pile_after_mm)
                                    : run_on_mm;
    const double behind_grains = 0.5 * settings_.width_mm * active_mm * h / grain_mm3;
    particle_seconds += grains(active_mm) * (warmup_mm + settings_.measure_mm + with_pile_mm) / v +
                        behind_grains * (run_on_mm - with_pile_mm) / v;
  }
  return spheres_per_grain * particle_seconds / dt_;
}

WindowResult WindowDem::run(const LayerCommands& c, double silica_rolling_friction,
                            std::chrono::steady_clock::time_point deadline, bool short_cold_start) noexcept {
  WindowResult r;
  r.time_step_s = dt_;
  std::array<char, 96> msg{};
  if (!check_commands(c, msg) || !(silica_rolling_friction >= 0 && silica_rolling_friction < 10)) {
    r.error = PredictError::invalid_commands;
    return r;
  }
  // Counter-based randomness keyed by the seed and the layer: the same inputs, the same bits.
  random_key_ = splitmix64(settings_.seed * 0x100000001b3ULL + c.layer);
  random_counter_ = 0;
  overflow_ = diverged_ = false;
  lost_ahead_ = 0;
  rolling_[kCeramsite] = sand_.ceramsite_rolling_friction;
  rolling_[kSilica] = silica_rolling_friction;
  thickness_m_ = c.thickness_mm * 1e-3;
  silica_number_fraction_ = silica_number_fraction(sand_, c.silica_mass_fraction);

  // The walls' fastest speed this layer (cruise plus vibration, A w), for mark_near_walls: a list
  // lasts at most kRebuildSteps steps. (1.001: rounding.)
  {
    double wall_speed = 0;
    for (int s = 0; s < c.segment_count; ++s) {
      const CommandSegment& g = c.segments[s];
      wall_speed = std::max(wall_speed, std::abs(g.speed_mm_s) * 1e-3 + 2 * kPi * g.frequency_Hz * g.amplitude_mm * 1e-3);
    }
    wall_margin_m_ = 1.001 * (skin_m_ + wall_speed * double(kRebuildSteps) * dt_);
  }

  // The substrate: this core's previous deposit dropped by h, or the rough floor.
  count_ = 0;
  const bool on_previous = c.substrate == Substrate::previous_layer && have_previous_deposit_;
  old_layer_wakes_ = wakes_old_layer(c);  // before the deposit is handed over below
  if (on_previous) {
    tile_count_ = deposit_count_;
    for (int k = 0; k < deposit_count_; ++k) {
      tile_x_[k] = deposit_x_[k]; tile_y_[k] = deposit_y_[k]; tile_z_[k] = deposit_z_[k];
      tile_r_[k] = deposit_r_[k]; tile_material_[k] = deposit_material_[k];
    }
    tile_length_m_ = deposit_length_m_;
    // The previous slab, dropped by h, now spans -h - h_prev .. -h; what lay below it (kept
    // down to a grain below the slab) is stood in for by the platform under that.
    platform_z_ = -thickness_m_ - previous_thickness_m_ - d_max_m_;
  } else {
    make_floor_tile(std::max(2e-3, 8 * sand_.floor_grain_diameter_mm * 1e-3));
    platform_z_ = -thickness_m_ - sand_.floor_grain_diameter_mm * 1e-3 * settings_.particle_scale;
  }
  // The old deposit is now this layer's tile; this layer's own is recorded as it is measured,
  // and becomes the next layer's substrate only if its last segment was measured in full. The
  // same for the pile (carry_pile).
  deposit_count_ = 0;
  have_previous_deposit_ = false;
  const bool warm = will_carry_pile(c);
  have_pile_ = false;
  Recoater rc{0, 0};
  sort_tile();
  grid_y0_ = -behind_m_;
  next_tile_y_ = grid_y0_ - tile_length_m_;  // start a tile behind the grid
  place_substrate(ahead_m_);
  time_s_ = 0;
  feed_trials_owed_ = 0;
  pile_drop_y_ = kNoPileDrop;
  list_valid_ = false;
  built_at_ = 0;
  std::uint64_t steps = 0;
  int peak = 0;
  bool stopped = false;
  auto out_of_time = [&]() { return (steps & 127) == 0 && std::chrono::steady_clock::now() >= deadline; };

  auto one_step = [&](double speed, double freq, double amp, bool measuring) {
    step_ = steps + 2;  // slot stamps: a stamp of step_ - 1 is last step's contact
    const double w = 2 * kPi * freq;
    // The recoater: cruise position plus the vibration (along y, A sin(w t)).
    rc.vy = speed + amp * w * std::cos(w * time_s_);
    rc.y_front = cruise_y_ + amp * std::sin(w * time_s_);
    // The list is rebuilt when a grain has moved half the skin, or every kRebuildSteps steps so
    // that the feed, the freezing and the measuring keep pace with the blade (it moves about
    // 0.4 um per step at 160 mm/s; 32 steps are 13 um, a tenth of a grain).
    if (!list_valid_ || list_may_miss_contact() || steps - built_at_ >= kRebuildSteps) {
      retire(measuring);
      place_substrate(rc.y_front + ahead_m_);
      if (old_layer_wakes_) wake_old_layer(rc.y_front + settings_.old_layer_mobile_ahead_mm * 1e-3);
      build_grid(rc.y_front);
      if (pile_drop_y_ == kNoPileDrop) feed(rc.y_front, rc.vy);
      find_pairs();
      mark_near_walls(rc);
      list_valid_ = true;
      built_at_ = steps;
    }
    compute_forces(rc, dt_);
    integrate(dt_);
    feed_trials_owed_ += feed_trials_per_step_;
    time_s_ += dt_;
    cruise_y_ += speed * dt_;
    ++steps;
    r.particle_steps += std::uint64_t(count_);
    peak = std::max(peak, count_);
  };

  // Prefeed: the recoater vibrates at its start, building the pile (the full engine's prefeed).
  // A warm start places the carried pile instead (carry_pile), the blade then moving at the
  // first segment's speed plus its vibration's (A w cos 0).
  cruise_y_ = 0;
  const CommandSegment& first = c.segments[0];
  active_m_ = active_stretch_m(first.speed_mm_s);
  bins_in_segment_ = 0;
  if (warm) {
    r.warm_start = true;
    r.carried_spheres = place_pile(first.speed_mm_s * 1e-3 + first.amplitude_mm * 1e-3 * 2 * kPi * first.frequency_Hz);
  }
  while (!warm && time_s_ < settings_.prefeed_s && !overflow_ && !diverged_) {
    if (out_of_time()) { stopped = true; break; }
    one_step(0.0, first.frequency_Hz, first.amplitude_mm * 1e-3, false);
  }

  const double bin_m = settings_.bin_mm * 1e-3;
  const int bins_per_segment = int(std::ceil(settings_.measure_mm / settings_.bin_mm));
  std::fill(bin_volume_m3_.begin(), bin_volume_m3_.end(), 0.0);
  double total_w = 0, total_p = 0, total_var = 0;
  int total_bins = 0;
  for (int s = 0; s < c.segment_count && !stopped && !overflow_ && !diverged_; ++s) {
    const CommandSegment& seg = c.segments[s];
    const double v = seg.speed_mm_s * 1e-3, f = seg.frequency_Hz, a = seg.amplitude_mm * 1e-3;
    const double start_y = cruise_y_;
    active_m_ = active_stretch_m(seg.speed_mm_s);
    // Warm-up: the pile adapts to the new commands; nothing is measured. From an empty start it
    // first has to form (cold_warmup_mm).
    const bool cold_first = s == 0 && !warm && settings_.cold_warmup_mm >= 0;
    if (cold_first && short_cold_start) r.short_cold_start = true;
    const double warmup_mm = cold_first && !short_cold_start ? settings_.cold_warmup_mm : settings_.warmup_mm;
    while (cruise_y_ - start_y < warmup_mm * 1e-3 && !overflow_ && !diverged_) {
      if (out_of_time()) { stopped = true; break; }
      one_step(v, f, a, false);
    }
    if (stopped || overflow_ || diverged_) break;
    // Measure the deposit this segment lays: the bins begin at the blade's back face as the
    // warm-up ends (what lies behind it was laid earlier), and the segment's commands go on
    // until the drop line has passed the last bin, the measured stretch plus the active and
    // frozen stretches (2 mm at 160 mm/s by default) further, so that every measured grain was laid and
    // settled under these commands. (Until model version 2 the bins began at the drop line,
    // 1.5 mm further back: the measured stretch was laid from before the warm-up;
    // docs/accuracy.md, "Where the window measures".)
    measure_y0_ = cruise_y_ - sand_.blade_thickness_mm * 1e-3;
    bin_base_ = s * bins_per_segment;
    bins_in_segment_ = bins_per_segment;
    record_deposit_ = (s == c.segment_count - 1);
    const double measure_end_y = measure_y0_ + bins_per_segment * bin_m;
    const bool drop_pile = record_deposit_ && settings_.drop_pile_after_mm >= 0;
    const double pile_drop_at_y = measure_end_y + settings_.drop_pile_after_mm * 1e-3;
    bool pile_kept = false;
    while (drop_line_y() < measure_end_y && !overflow_ && !diverged_) {
      if (out_of_time()) { stopped = true; break; }
      if (drop_pile && pile_drop_y_ == kNoPileDrop && cruise_y_ - sand_.blade_thickness_mm * 1e-3 >= pile_drop_at_y) {
        pile_drop_y_ = cruise_y_ - sand_.blade_thickness_mm * 1e-3;  // the back face, now
        list_valid_ = false;                                        // retire() drops the pile next step
        if (settings_.carry_pile > 0) pile_kept = keep_pile(pile_drop_y_, rc.y_front, rc.vy);
      }
      one_step(v, f, a, true);
    }
    if (record_deposit_ && !drop_pile && !stopped && settings_.carry_pile > 0)  // the pile kept to the end
      pile_kept = keep_pile(cruise_y_ - sand_.blade_thickness_mm * 1e-3, rc.y_front, rc.vy);
    retire(true);
    // Bins fully passed by the drop line are complete.
    const int complete = std::clamp(int((drop_line_y() - measure_y0_) / bin_m + 1e-9), 0, bins_per_segment);
    bins_in_segment_ = 0;
    if (complete == 0) break;
    const double bin_volume = bin_m * width_m_ * thickness_m_;
    double sum = 0, sum2 = 0;
    for (int b = 0; b < complete; ++b) {
      const double p = 1 - bin_volume_m3_[std::size_t(bin_base_ + b)] / bin_volume;
      sum += p;
      sum2 += p * p;
    }
    const double mean = sum / complete;
    const double var = complete > 1 ? std::max(0.0, (sum2 - complete * mean * mean) / (complete - 1)) : 0.0;
    r.segment_porosity[s] = mean;
    r.segment_bins[s] = complete;
    total_bins += complete;
    // Weighted by the segment's length along the pass; the mean's variance from the bins.
    const double w = seg.length_mm;
    total_w += w;
    total_p += w * mean;
    total_var += w * w * (complete > 1 ? var / complete : 0.0);
    if (record_deposit_ && complete == bins_per_segment && deposit_count_ > 0) {
      deposit_length_m_ = complete * bin_m;
      previous_thickness_m_ = thickness_m_;
      have_previous_deposit_ = true;
    }
    if (record_deposit_ && complete == bins_per_segment && pile_kept && !overflow_ && !diverged_) {
      have_pile_ = true;
      pile_silica_mass_fraction_ = c.silica_mass_fraction;
      pile_segment_ = seg;
      pile_thickness_mm_ = c.thickness_mm;
    }
  }
  r.steps = steps;
  r.peak_spheres = peak;
  r.bins = total_bins;
  r.stopped_at_deadline = stopped;
  r.lost_ahead = lost_ahead_;
  if (overflow_) r.error = PredictError::capacity_exceeded;
  else if (diverged_) r.error = PredictError::engine_failed;
  if (total_w > 0) {
    r.porosity = total_p / total_w;
    r.porosity_se = std::sqrt(total_var) / total_w;
  }
  return r;
}

}  // namespace recoat::firmware
