//! From one solved contact patch to wear on the wheel (and rail) profile (SPEC §4.2).
//!
//! Per dissipating element e of the FASTSIM map (the slip region, and each strip's trailing
//! cell with its edge release — `contact::fastsim`'s module doc; adhesion does not wear):
//! `x_e = (Tγ/A)_e = |t_e|·|γ_e|` (traction Pa × 1e-6 → N/mm², γ dimensionless),
//! `W_e = rate(x_e)·A_e` (mg per metre rolled; A_e in mm²); elements with |γ| > 0.1 are counted
//! as type III (outside the law's validated range). Strip i (lateral position y_i in the contact
//! plane, width dy along the profile) collects `W_T,i = Σ W_e`; the strip is placed on the
//! profile at arc position `s_c + lateral_direction·y_i` (s_c the arc position of the contact
//! point) and its mass is spread uniformly over its arc interval into the grid cells it
//! overlaps. A wheel cell k of arc length ds_k at rolling radius `r_k = r_c + z_c − z_k`
//! receives the normal depth `m_k / (ρ·2π r_k·ds_k)` — the SPEC's `U_i = W_T,i/(ρ·2πr·dy_i)`
//! resolved per cell, so `ρ·Σ_k depth_k·ds_k·2π r_k = Σ_e W_e·distance` exactly. A rail cell is
//! worn once per wheel passage over each metre of rail: depth `m_k/(ρ·1 m·ds_k)` per passage.
//!
//! The depth is the thickness of the layer normal to the profile; [`super::update`] removes it
//! along the local normal (vertical ·cos δ, lateral ·sin δ). `profile_slope_angle_rad` is
//! checked for range only: the mapping uses the profile's own arc length and normals.

use super::error::{WearError, check};
use super::grid::ProfileGrid;
use super::law::{STEEL_DENSITY_MG_PER_MM3, TYPE3_SLIP, WearLaw};
use crate::contact::{FastsimWorkspace, HertzPatch};
use crate::profile::Profile;
use std::f64::consts::PI;

/// Default vehicle speed for [`WearAccumulator::add_patch`] (m/s, SPEC §7 default 40 m/s);
/// it only matters for the Archard map's slip-velocity lookup.
pub const DEFAULT_SPEED_MPS: f64 = 40.0;

/// Where a patch sits on the wheel profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PatchPlacement {
    /// Contact point on the wheel, wheel profile frame (m).
    pub y_wheel_m: f64,
    /// Angle of the wheel profile at the contact point in its own frame, atan(dz/dy) (rad).
    pub profile_slope_angle_rad: f64,
    /// Rolling radius at the contact point (m).
    pub rolling_radius_m: f64,
    /// +1 if the patch's lateral axis y points toward +y of the wheel profile frame, −1 if not.
    pub lateral_direction: f64,
}

/// Where a patch sits on the rail profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RailPlacement {
    /// Contact point on the rail, rail profile frame (m).
    pub y_rail_m: f64,
    /// +1 if the patch's lateral axis y points toward +y of the rail profile frame, −1 if not.
    pub lateral_direction: f64,
}

/// What one patch removed.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PatchWear {
    /// Mass removed (mg; wheel: over the distance rolled; rail: per metre of rail × passages).
    pub mass_mg: f64,
    /// Dissipating elements with |γ| > 0.1 (type III, outside the law's range).
    pub type3_elements: usize,
    /// Dissipating elements (the slip region and the strips' trailing cells).
    pub sliding_elements: usize,
    /// Frictional work per metre rolled of the patch, Σ_e |t_e|·|γ_e|·A_e (N): the wear law's
    /// input summed, equal to FASTSIM's `friction_work_n` (slip antiparallel to traction).
    pub friction_work_n: f64,
}

/// Wear of one element: Tγ/A (N/mm²), rate (mg/(mm²·m)), mass per metre rolled (mg/m).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ElementWear {
    /// x = |t|·|γ| (N/mm²).
    pub t_gamma_over_a_n_per_mm2: f64,
    /// Law rate (mg/(mm²·m rolled)).
    pub rate_mg_per_mm2_m: f64,
    /// W_e = rate·A_e (mg/m rolled).
    pub mass_mg_per_m: f64,
    /// Whether the element dissipates (slides, or releases its strip's edge traction).
    pub sliding: bool,
    /// |γ| > 0.1.
    pub type3: bool,
}

/// Wear of element e of a solved FASTSIM map at vehicle speed V (m/s); zero where the element
/// does not dissipate (adhesion; the trailing cell of a strip dissipates its edge release).
pub fn element_wear(ws: &FastsimWorkspace, e: usize, law: &WearLaw, speed_mps: f64) -> ElementWear {
    let slip = [ws.slip_x()[e], ws.slip_y()[e]];
    let traction = [ws.tx_pa()[e], ws.ty_pa()[e]];
    wear_of(
        slip,
        traction,
        ws.pressure_pa()[e],
        ws.area_m2()[e],
        law,
        speed_mps,
    )
}

/// [`element_wear`] of an element given its slip, traction (Pa), pressure (Pa) and area (m²).
#[inline]
fn wear_of(
    [sx, sy]: [f64; 2],
    [tx, ty]: [f64; 2],
    pressure_pa: f64,
    area_m2: f64,
    law: &WearLaw,
    speed_mps: f64,
) -> ElementWear {
    if sx == 0.0 && sy == 0.0 {
        return ElementWear::default();
    }
    // √(a² + b²) rather than hypot: no overflow risk at these magnitudes, several times faster.
    let slip = (sx * sx + sy * sy).sqrt();
    let x = (tx * tx + ty * ty).sqrt() * slip * 1e-6;
    let rate = law.element_rate_mg_per_mm2_m(x, pressure_pa, slip * speed_mps, slip);
    ElementWear {
        t_gamma_over_a_n_per_mm2: x,
        rate_mg_per_mm2_m: rate,
        mass_mg_per_m: rate * area_m2 * 1e6,
        sliding: true,
        type3: slip > TYPE3_SLIP,
    }
}

fn check_workspace(ws: &FastsimWorkspace, patch: &HertzPatch) -> Result<(), WearError> {
    let (a, b) = ws.semi_axes_m();
    let same = |u: f64, v: f64| (u - v).abs() <= 1e-12 * v.abs();
    if patch.is_unloaded() || (same(a, patch.a_m) && same(b, patch.b_m)) {
        Ok(())
    } else {
        Err(WearError::WorkspaceMismatch {
            ws_a_mm: a * 1e3,
            ws_b_mm: b * 1e3,
            a_mm: patch.a_m * 1e3,
            b_mm: patch.b_m * 1e3,
        })
    }
}

fn check_direction(d: f64) -> Result<f64, WearError> {
    check("lateral direction", "+1 or -1", d, |v| {
        v == 1.0 || v == -1.0
    })
}

/// Shared accumulation: strips → arc intervals → cells. `perimeter(k)` is the length (m) over
/// which cell k's mass is spread along the rolling direction; `amount` multiplies W (mg/m).
#[allow(clippy::too_many_arguments)]
fn deposit(
    grid: &ProfileGrid,
    depth: &mut [f64],
    ws: &FastsimWorkspace,
    patch: &HertzPatch,
    y_contact_m: f64,
    lateral_direction: f64,
    law: &WearLaw,
    speed_mps: f64,
    amount: f64,
    perimeter: impl Fn(usize) -> f64,
) -> Result<PatchWear, WearError> {
    check_workspace(ws, patch)?;
    check("contact point y (m)", "finite", y_contact_m, |_| true)?;
    check_direction(lateral_direction)?;
    check("vehicle speed (m/s)", ">= 0", speed_mps, |v| v >= 0.0)?;
    let mut out = PatchWear::default();
    if patch.is_unloaded() {
        return Ok(out);
    }
    let (y_lo, y_hi) = (grid.y_m[0], grid.y_m[grid.len() - 1]);
    let s_c = if (y_lo..=y_hi).contains(&y_contact_m) {
        grid.arc_at(y_contact_m)
    } else {
        f64::NAN
    };
    let b = patch.b_m;
    if !(s_c - b >= grid.edge_s_m[0] && s_c + b <= grid.edge_s_m[grid.len()]) {
        return Err(WearError::PatchOutsideProfile {
            y_mm: y_contact_m * 1e3,
            half_width_mm: b * 1e3,
            y_min_mm: y_lo * 1e3,
            y_max_mm: y_hi * 1e3,
        });
    }
    let dy = ws.dy_m();
    let (sx, sy, tx, ty) = (ws.slip_x(), ws.slip_y(), ws.tx_pa(), ws.ty_pa());
    let (pn, area) = (ws.pressure_pa(), ws.area_m2());
    for j in 0..ws.ny() {
        let mut strip_mg_per_m = 0.0;
        // The strip's adhesion cells ahead of its first dissipating one wear nothing; the
        // rest as zipped slices (no bounds check per element: the hot path).
        let r = ws.dissipating_cells(j);
        let cells = (sx[r.clone()].iter().zip(&sy[r.clone()]))
            .zip(tx[r.clone()].iter().zip(&ty[r.clone()]))
            .zip(pn[r.clone()].iter().zip(&area[r]));
        for (((&sx, &sy), (&tx, &ty)), (&pn, &area)) in cells {
            let w = wear_of([sx, sy], [tx, ty], pn, area, law, speed_mps);
            if w.sliding {
                out.sliding_elements += 1;
                out.type3_elements += usize::from(w.type3);
                out.friction_work_n += w.t_gamma_over_a_n_per_mm2 * area * 1e6;
                strip_mg_per_m += w.mass_mg_per_m;
            }
        }
        let mass = strip_mg_per_m * amount;
        if mass == 0.0 {
            continue;
        }
        let yc = ws.y_m()[ws.index(j, 0)];
        let s0 = s_c + lateral_direction * (yc - 0.5 * dy);
        let s1 = s_c + lateral_direction * (yc + 0.5 * dy);
        grid.spread(
            depth,
            s0.min(s1),
            s0.max(s1),
            mass,
            STEEL_DENSITY_MG_PER_MM3,
            &perimeter,
        );
        out.mass_mg += mass;
    }
    Ok(out)
}

macro_rules! accumulator_common {
    () => {
        /// Normal depth per grid node (m) accumulated so far.
        pub fn depth_m(&self) -> &[f64] {
            &self.depth_m
        }
        /// Grid nodes y (m, profile frame), uniform spacing.
        pub fn grid_y_m(&self) -> &[f64] {
            &self.grid.y_m
        }
        /// Profile z at the grid nodes (m).
        pub fn grid_z_m(&self) -> &[f64] {
            &self.grid.z_m
        }
        /// Arc length of each node's cell along the profile (m).
        pub fn cell_length_m(&self) -> &[f64] {
            &self.grid.ds_m
        }
        /// Grid spacing dy (m).
        pub fn grid_dy_m(&self) -> f64 {
            self.grid.dy_m
        }
        /// Total mass removed so far (mg).
        pub fn mass_mg(&self) -> f64 {
            self.mass_mg
        }
        /// Worn cross-section area Σ depth·ds (m²).
        pub fn worn_area_m2(&self) -> f64 {
            self.depth_m
                .iter()
                .zip(&self.grid.ds_m)
                .map(|(d, s)| d * s)
                .sum()
        }
        /// Largest normal depth (m).
        pub fn max_depth_m(&self) -> f64 {
            self.depth_m.iter().fold(0.0, |m, &d| m.max(d))
        }
        /// Multiplies everything accumulated by `m` (e.g. laps per iteration).
        pub fn scale(&mut self, m: f64) {
            self.depth_m.iter_mut().for_each(|d| *d *= m);
            self.mass_mg *= m;
        }
        /// Forgets everything accumulated (the grid stays).
        pub fn clear(&mut self) {
            self.depth_m.fill(0.0);
            self.mass_mg = 0.0;
        }
        /// Profile point y (m) at arc position s (m) along the grid (reporting helper).
        pub fn y_at_arc_m(&self, s_m: f64) -> f64 {
            self.grid.y_at_arc(s_m)
        }
        /// Arc position (m) of profile point y (m) inside the grid.
        pub fn arc_at_m(&self, y_m: f64) -> f64 {
            self.grid.arc_at(y_m)
        }
        /// Arc position of each grid node (m).
        pub fn grid_s_m(&self) -> &[f64] {
            &self.grid.s_m
        }
    };
}

/// Normal wear depth accumulated on a wheel profile's uniform lateral grid.
#[derive(Debug, Clone)]
pub struct WearAccumulator {
    grid: ProfileGrid,
    depth_m: Vec<f64>,
    mass_mg: f64,
    speed_mps: f64,
}

impl WearAccumulator {
    /// Accumulator on `profile` (the wheel) at grid spacing dy (m, (0, 1 mm]).
    pub fn new(profile: &Profile, grid_dy_m: f64) -> Result<Self, WearError> {
        let grid = ProfileGrid::new(profile, grid_dy_m)?;
        Ok(Self {
            depth_m: vec![0.0; grid.len()],
            grid,
            mass_mg: 0.0,
            speed_mps: DEFAULT_SPEED_MPS,
        })
    }

    /// Sets the vehicle speed (m/s) [`Self::add_patch`] uses for slip velocities (Archard).
    pub fn set_speed_mps(&mut self, speed_mps: f64) -> Result<(), WearError> {
        self.speed_mps = check("vehicle speed (m/s)", ">= 0", speed_mps, |v| v >= 0.0)?;
        Ok(())
    }

    /// Adds the wear of one solved patch over `distance_rolled_m` (= V·Δt) at the configured
    /// speed; see [`Self::add_patch_at_speed`].
    pub fn add_patch(
        &mut self,
        ws: &FastsimWorkspace,
        patch: &HertzPatch,
        placement: &PatchPlacement,
        law: &WearLaw,
        distance_rolled_m: f64,
    ) -> Result<PatchWear, WearError> {
        self.add_patch_at_speed(ws, patch, placement, law, distance_rolled_m, self.speed_mps)
    }

    /// Adds the wear of one solved patch (module doc) over `distance_rolled_m` at vehicle speed
    /// V (m/s; slip velocity = slip·V). Allocates nothing.
    pub fn add_patch_at_speed(
        &mut self,
        ws: &FastsimWorkspace,
        patch: &HertzPatch,
        placement: &PatchPlacement,
        law: &WearLaw,
        distance_rolled_m: f64,
        speed_mps: f64,
    ) -> Result<PatchWear, WearError> {
        check("distance rolled (m)", ">= 0", distance_rolled_m, |v| {
            v >= 0.0
        })?;
        let r_c = check(
            "rolling radius (m)",
            "> 0",
            placement.rolling_radius_m,
            |v| v > 0.0,
        )?;
        check(
            "profile slope angle (rad)",
            "in (-pi/2, pi/2)",
            placement.profile_slope_angle_rad,
            |v| v.abs() < 0.5 * PI,
        )?;
        let y_c = placement.y_wheel_m;
        let r0 = r_c + self.grid.profile.z_at(y_c); // rolling radius r = r0 − z
        let z = &self.grid.z_m;
        let w = deposit(
            &self.grid,
            &mut self.depth_m,
            ws,
            patch,
            y_c,
            placement.lateral_direction,
            law,
            speed_mps,
            distance_rolled_m,
            |k| 2.0 * PI * (r0 - z[k]),
        )?;
        self.mass_mg += w.mass_mg;
        Ok(w)
    }

    /// Worn volume Σ depth·ds·2π(r0 − z) (m³) for nominal radius r0 (m): with ρ it equals
    /// the mass removed (Pappus per cell).
    pub fn worn_volume_m3(&self, nominal_radius_m: f64) -> f64 {
        (0..self.depth_m.len())
            .map(|k| {
                self.depth_m[k]
                    * self.grid.ds_m[k]
                    * 2.0
                    * PI
                    * (nominal_radius_m - self.grid.z_m[k])
            })
            .sum()
    }

    /// Adds a given normal depth per grid node (m, e.g. a measured or synthetic layer); the
    /// mass grows by ρ·Σ d·ds·2π(r0 − z) for nominal radius r0 (m). Returns that mass (mg).
    pub fn add_depth_m(
        &mut self,
        depth_m: &[f64],
        nominal_radius_m: f64,
    ) -> Result<f64, WearError> {
        check_len(depth_m.len(), self.depth_m.len())?;
        let before = self.worn_volume_m3(nominal_radius_m);
        self.depth_m
            .iter_mut()
            .zip(depth_m)
            .for_each(|(a, d)| *a += d);
        let mass =
            (self.worn_volume_m3(nominal_radius_m) - before) * STEEL_DENSITY_MG_PER_MM3 * 1e9;
        self.mass_mg += mass;
        Ok(mass)
    }

    /// Adds `k` times what `other` accumulated (the same grid: both built on one profile at one
    /// spacing), the mass with it — the weighted sum of several cases' wear on the same wheel.
    pub fn add_scaled(&mut self, other: &WearAccumulator, k: f64) -> Result<(), WearError> {
        check_len(other.depth_m.len(), self.depth_m.len())?;
        if other.grid.dy_m != self.grid.dy_m || other.grid.y_m.first() != self.grid.y_m.first() {
            return Err(WearError::InvalidParameter {
                what: "grid spacing (m) of the accumulator added",
                requirement: "the same grid (profile and spacing) as the sum's",
                value: other.grid.dy_m,
            });
        }
        self.depth_m
            .iter_mut()
            .zip(&other.depth_m)
            .for_each(|(a, d)| *a += k * d);
        self.mass_mg += k * other.mass_mg;
        Ok(())
    }

    accumulator_common!();
}

fn check_len(given: usize, grid: usize) -> Result<(), WearError> {
    if given == grid {
        Ok(())
    } else {
        Err(WearError::InvalidParameter {
            what: "depth array length",
            requirement: "equal to the number of grid nodes",
            value: given as f64,
        })
    }
}

/// Normal wear depth accumulated on a rail profile's grid, per wheel passage (module doc).
#[derive(Debug, Clone)]
pub struct RailWearAccumulator {
    grid: ProfileGrid,
    depth_m: Vec<f64>,
    mass_mg: f64,
}

impl RailWearAccumulator {
    /// Accumulator on `profile` (the rail, in its own frame) at grid spacing dy (m).
    pub fn new(profile: &Profile, grid_dy_m: f64) -> Result<Self, WearError> {
        let grid = ProfileGrid::new(profile, grid_dy_m)?;
        Ok(Self {
            depth_m: vec![0.0; grid.len()],
            grid,
            mass_mg: 0.0,
        })
    }

    /// Adds the rail wear of one patch for `passages` wheel passages over the rail section the
    /// accumulator stands for (for a sample covering d metres of a lap of length L: d/L per
    /// wheel). Mass is mg per metre of rail. Allocates nothing.
    pub fn add_patch(
        &mut self,
        ws: &FastsimWorkspace,
        patch: &HertzPatch,
        placement: &RailPlacement,
        law: &WearLaw,
        speed_mps: f64,
        passages: f64,
    ) -> Result<PatchWear, WearError> {
        check("wheel passages", ">= 0", passages, |v| v >= 0.0)?;
        let w = deposit(
            &self.grid,
            &mut self.depth_m,
            ws,
            patch,
            placement.y_rail_m,
            placement.lateral_direction,
            law,
            speed_mps,
            passages,
            |_| 1.0,
        )?;
        self.mass_mg += w.mass_mg;
        Ok(w)
    }

    /// Adds a given normal depth per grid node (m); mass grows by ρ·Σ d·ds·1 m (mg per metre
    /// of rail), which is returned.
    pub fn add_depth_m(&mut self, depth_m: &[f64]) -> Result<f64, WearError> {
        check_len(depth_m.len(), self.depth_m.len())?;
        let area: f64 = depth_m
            .iter()
            .zip(&self.grid.ds_m)
            .map(|(d, s)| d * s)
            .sum();
        self.depth_m
            .iter_mut()
            .zip(depth_m)
            .for_each(|(a, d)| *a += d);
        let mass = area * STEEL_DENSITY_MG_PER_MM3 * 1e9;
        self.mass_mg += mass;
        Ok(mass)
    }

    accumulator_common!();
}

#[cfg(test)]
#[path = "patch_tests.rs"]
mod tests;
