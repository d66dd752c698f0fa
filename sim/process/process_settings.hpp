// The recoating process a scene describes in its [process] table (PHYSICS.md §4, issue 3): a job
// box whose build platform drops by one layer thickness before each pass, a recoater made of a
// hopper with a discharge slot and a scraper blade behind it, travelling along +y at a speed
// profile (accelerate, cruise, stop) while the hopper vibrates, then returning to its start, for
// a number of layers in a row; what is measured on each layer; the binder that bonds it.
//
// SI units in the struct (the scene file gives millimetres where its key says _mm). The machine
// geometry these settings produce, and the timetable of a run, are in recoater_layout.hpp; every
// key with its default and source is in docs/scenes.md.
#pragma once

#include "sim/core/types.hpp"

#include <string>

namespace recoat::sim {

struct JobBoxSettings {
  double length_m = 10e-3;          // platform length along y (the bed the recoater spreads)
  double wall_thickness_m = 0.5e-3; // the job box's back and end walls
  double platform_thickness_m = 0.5e-3;
  std::string material = "steel";
  // A monolayer of fixed grains on the platform (rough_floor.hpp): the bound layers a print
  // starts on. Off, the first layer is spread onto bare steel.
  bool rough_floor = true;
  double rough_floor_coverage = 0.5;
  // The end wall stands at y = length, its top flush with the layer's top, as a printer's job box
  // has one. Off, the platform simply ends there and the sand pushed past it falls out of the
  // domain, as into an overflow: the pile is never stopped by a wall, so a short box's layer is
  // not packed by the pile meeting the wall before its end (docs/accuracy.md, "An open end: a
  // level reference at half the cost"; the full-engine reference job runs so).
  bool end_wall = true;
};

struct RecoaterSettings {
  double speed_m_s = 0.160;         // cruise speed of the pass (reference study: 120-200 mm/s)
  double acceleration_m_s2 = 5.0;   // to and from the cruise speed, pass and return
  double return_speed_m_s = 0.400;  // travelling back to the start, not spreading
  double blade_thickness_m = 0.3e-3;
  double slot_width_m = 0.6e-3;     // gap between the blade's front face and the hopper's front wall
  double slot_height_m = 0.4e-3;    // slot exit above the blade's lower edge
  double hopper_height_m = 8e-3;    // front wall height above the outlet
  double hopper_wall_angle_deg = 60; // front wall from the horizontal
  double start_gap_m = 0.2e-3;      // at the start the slot's front edge is this far behind y = 0
  double overtravel_m = 1.5e-3;     // blade travels this far past the end wall
  std::string material = "steel";
};

struct VibrationSettings {
  double frequency_Hz = 100;
  double amplitude_m = 0.05e-3;
  Vec3 direction = Vec3::UnitY();
};

struct SandSettings {
  std::string silica_type = "silica";       // particle type names in the scene
  std::string ceramsite_type = "ceramsite";
  double silica_mass_fraction = 0.3;        // 3:7 by mass
  double charge_kg = 12e-6;                 // hopper charge, topped up to this after each pass
  double charge_solid_fraction = 0.25;      // of the loose cloud the charge is poured in as
  double pour_speed_m_s = 0.5;              // downward speed of poured grains
};

struct TimingSettings {
  double settle_before_first_pass_s = 0.012;  // the first charge falls into the hopper
  double prefeed_s = 0.010;                   // the hopper vibrates at the start before each pass,
                                              // building the pile in front of the blade
  double settle_after_pass_s = 0.002;         // before the layer is measured
  double settle_before_pass_s = 0.002;        // after the return, before the next pass
  double settle_after_last_pass_s = 0.005;    // the run's end after the last measurement
};

struct MeasureSettings {
  double region_y0_m = 4e-3;        // measuring region along y, within the job box
  double region_y1_m = 9e-3;
  int profile_cells = 10;
  double roughness_cell_m = 0.3e-3;
  bool bonds = true;                // form binder bridges and run the shear test per layer
  double bond_sample_length_m = 1.5e-3;  // along y, centred in the measuring region
};

struct ProcessSettings {
  int layers = 5;
  double layer_thickness_m = 0.28e-3;  // reference study
  double strip_width_m = 1.5e-3;       // periodic width across the bed (x)
  JobBoxSettings job_box;
  RecoaterSettings recoater;
  VibrationSettings vibration;
  SandSettings sand;
  TimingSettings timing;
  MeasureSettings measure;
};

}  // namespace recoat::sim
