//! Wear of one loaded contact point on one wheel (SPEC §3–§4): Hertz ellipse from the point's
//! curvatures and load, FASTSIM (20 × 20 by default) for the slip/adhesion map, then the T-gamma
//! law per sliding element mapped onto the wheel profile through the contact point.
//!
//! Near-conformal points whose relative curvature is not positive definite get the same fallback
//! as the dynamics' contact table (the smaller curvature raised to 5 % of the larger). The
//! patch's lateral axis points to the track's left: toward +y of the LEFT wheel's profile frame
//! (lateral direction +1) and −y of the RIGHT wheel's (−1).

use crate::contact::{
    ContactGap, Creepages, FastsimWorkspace, HertzPatch, Material, PrincipalCurvatures,
    contact_patch, fastsim,
};
use crate::geometry::ContactPoint;
use crate::geometry::RailPair;
use crate::profile::Profile;
use crate::wear::{PatchPlacement, PatchWear, WearAccumulator, WearLaw};

/// A contact point with its load and creepages.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadedPoint {
    /// Geometry (wheel profile position, rolling radius, contact angle, radii).
    pub geometry: ContactPoint,
    /// Normal load (N).
    pub normal_n: f64,
    /// Creepages.
    pub creep: Creepages,
}

impl LoadedPoint {
    /// The loaded point a recorded sample holds (its geometry, load and creepages).
    pub fn of_sample(p: &crate::dynamics::PointSample) -> Self {
        Self {
            geometry: p.geometry(),
            normal_n: p.normal_n,
            creep: Creepages {
                xi: p.xi,
                eta: p.eta,
                phi_per_m: p.phi_per_m,
            },
        }
    }
}

/// Hertz patch of a point at load N, with the near-conformal fallback and — given the wheel and
/// the inclined rail profile — the interpenetration bound of [`crate::contact::conformal`] (the
/// same call the dynamics' contact table makes).
pub fn patch_of(
    g: &ContactPoint,
    normal_n: f64,
    mat: &Material,
    profiles: Option<(&Profile, &Profile)>,
) -> Result<HertzPatch, String> {
    let curv = PrincipalCurvatures::from_geometry(
        g.rolling_radius_m,
        g.contact_angle_rad,
        g.wheel_transverse_radius_m,
        g.rail_transverse_radius_m,
    )
    .map_err(|e| e.to_string())?;
    let gap = profiles.map(|(wheel, rail)| ContactGap {
        wheel,
        y_wheel_m: g.y_wheel_m,
        rail,
        y_rail_m: g.y_rail_m,
    });
    contact_patch(normal_n, &curv, mat, gap.as_ref())
        .map(|b| b.patch)
        .map_err(|e| e.to_string())
}

/// Reusable evaluator: FASTSIM workspace, law, material, friction (no allocation per point).
/// Cloned once per wheel and lap when the wheels' wear is computed in parallel.
#[derive(Debug, Clone)]
pub struct PointWear {
    ws: FastsimWorkspace,
    /// Wear law.
    pub law: WearLaw,
    /// Material.
    pub material: Material,
    /// Friction coefficient.
    pub mu: f64,
    /// Inclined rail profiles (left, right) in the geometry's rail frame, for the conformal
    /// patch bound; `None` (the default) uses the point's curvatures alone.
    rails: Option<[Profile; 2]>,
    /// Frictional work per metre rolled of the last point added (N; 0 if it was unloaded).
    last_work_n: f64,
    /// The patch the last point added was worn on (None if it was unloaded).
    last_patch: Option<HertzPatch>,
}

impl PointWear {
    /// An evaluator with an nx × ny FASTSIM grid.
    pub fn new(
        grid: [usize; 2],
        law: WearLaw,
        material: Material,
        mu: f64,
    ) -> Result<Self, String> {
        Ok(Self {
            ws: FastsimWorkspace::stretched(grid[0], grid[1]).map_err(|e| e.to_string())?,
            law,
            material,
            mu,
            rails: None,
            last_work_n: 0.0,
            last_patch: None,
        })
    }

    /// Bounds every patch by the real wheel–rail gap on these rails
    /// ([`RailPair::inclined_for_gap`]), see [`crate::contact::conformal`].
    pub fn set_rails(&mut self, rails: &RailPair) -> Result<(), String> {
        self.rails = Some(rails.inclined_for_gap().map_err(|e| e.to_string())?);
        Ok(())
    }

    /// The Hertz patch the last [`Self::add`] wore (None when that point was unloaded).
    pub fn last_patch(&self) -> Option<HertzPatch> {
        self.last_patch
    }

    /// Frictional work per metre rolled, Σ_e |τ_e|·|s_e|·A_e (N), of the patch the last
    /// [`Self::add`] solved; 0 when that point was unloaded (nothing solved).
    pub fn last_friction_work_n(&self) -> f64 {
        self.last_work_n
    }

    /// Adds the wear of point `p` on wheel `side` (0 left, 1 right) of `profile` over
    /// `distance_m` rolled at `speed_mps` into `acc`. Unloaded points add nothing.
    pub fn add(
        &mut self,
        acc: &mut WearAccumulator,
        profile: &Profile,
        side: usize,
        p: &LoadedPoint,
        distance_m: f64,
        speed_mps: f64,
    ) -> Result<PatchWear, String> {
        self.add_on(acc, profile, side, p, None, distance_m, speed_mps)
    }

    /// As [`Self::add`], on the patch of semi-axes `axes_m` (a, b) when given — the patch the
    /// dynamics loaded (elastic normal model) — instead of solving the point's Hertz patch.
    #[allow(clippy::too_many_arguments)]
    pub fn add_on(
        &mut self,
        acc: &mut WearAccumulator,
        profile: &Profile,
        side: usize,
        p: &LoadedPoint,
        axes_m: Option<[f64; 2]>,
        distance_m: f64,
        speed_mps: f64,
    ) -> Result<PatchWear, String> {
        self.last_work_n = 0.0;
        self.last_patch = None;
        if p.normal_n.is_nan() || p.normal_n <= 0.0 || distance_m <= 0.0 {
            return Ok(PatchWear::default());
        }
        let g = &p.geometry;
        let patch = match axes_m {
            Some([a, b]) => HertzPatch::on_ellipse(a, b, p.normal_n),
            None => {
                let rail = self.rails.as_ref().map(|r| (profile, &r[side]));
                patch_of(g, p.normal_n, &self.material, rail)?
            }
        };
        fastsim(&patch, &p.creep, self.mu, &self.material, &mut self.ws)
            .map_err(|e| e.to_string())?;
        self.last_patch = Some(patch);
        let place = PatchPlacement {
            y_wheel_m: g.y_wheel_m,
            profile_slope_angle_rad: profile.eval(g.y_wheel_m).slope.atan(),
            rolling_radius_m: g.rolling_radius_m,
            lateral_direction: if side == 0 { 1.0 } else { -1.0 },
        };
        let w = acc
            .add_patch_at_speed(&self.ws, &patch, &place, &self.law, distance_m, speed_mps)
            .map_err(|e| {
                format!(
                    "wear of the point at wheel y = {:.2} mm: {e}",
                    g.y_wheel_m * 1e3
                )
            })?;
        self.last_work_n = w.friction_work_n;
        Ok(w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tread_point() -> LoadedPoint {
        LoadedPoint {
            geometry: ContactPoint {
                y_wheel_m: 0.0,
                y_rail_m: 0.0,
                y_track_m: 0.75,
                rolling_radius_m: 0.46,
                contact_angle_rad: 0.03,
                wheel_transverse_radius_m: f64::INFINITY,
                rail_transverse_radius_m: 0.3,
                gap_m: 0.0,
            },
            normal_n: 100e3,
            creep: Creepages {
                xi: 2e-3,
                eta: -1e-3,
                phi_per_m: 0.05,
            },
        }
    }

    /// Wear mass is linear in the distance rolled (the law is per metre): 2 m give twice 1 m
    /// to rounding.
    #[test]
    fn wear_mass_is_linear_in_distance() {
        let s = Profile::s1002();
        let mat = Material::new(210e9, 0.28).unwrap();
        let mut pw = PointWear::new([20, 20], WearLaw::seed(), mat, 0.36).unwrap();
        let mut a1 = WearAccumulator::new(&s, 1e-4).unwrap();
        let mut a2 = WearAccumulator::new(&s, 1e-4).unwrap();
        let w1 = pw.add(&mut a1, &s, 0, &tread_point(), 1.0, 40.0).unwrap();
        let w2 = pw.add(&mut a2, &s, 0, &tread_point(), 2.0, 40.0).unwrap();
        assert!(w1.mass_mg > 0.0);
        assert!((w2.mass_mg - 2.0 * w1.mass_mg).abs() < 1e-12 * w2.mass_mg);
    }

    /// With the spin mirrored, the right wheel (lateral direction −1) wears the mirror image of
    /// the left wheel: same mass, same depth centroid on the profile (to half a grid cell).
    #[test]
    fn right_wheel_wear_mirrors_left_wheel_wear() {
        let s = Profile::s1002();
        let mat = Material::new(210e9, 0.28).unwrap();
        let mut pw = PointWear::new([20, 20], WearLaw::seed(), mat, 0.36).unwrap();
        let mut l = WearAccumulator::new(&s, 1e-4).unwrap();
        let mut r = WearAccumulator::new(&s, 1e-4).unwrap();
        let p = tread_point();
        let mut q = p;
        q.creep.eta = -p.creep.eta;
        q.creep.phi_per_m = -p.creep.phi_per_m;
        let wl = pw.add(&mut l, &s, 0, &p, 1.0, 40.0).unwrap();
        let wr = pw.add(&mut r, &s, 1, &q, 1.0, 40.0).unwrap();
        assert!((wl.mass_mg - wr.mass_mg).abs() < 1e-9 * wl.mass_mg);
        let centroid = |a: &WearAccumulator| {
            let (mut m, mut my) = (0.0, 0.0);
            for (d, y) in a.depth_m().iter().zip(a.grid_y_m()) {
                m += d;
                my += d * y;
            }
            my / m
        };
        assert!((centroid(&l) - centroid(&r)).abs() < 0.5e-4);
    }
}
