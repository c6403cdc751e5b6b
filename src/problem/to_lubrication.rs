//! From a problem file to the lubrication solver's inputs: the lubricant model, the thermal
//! properties of the two solids and the composite texture profile of the flanks.

use super::{Flanks, LubricantSection, Problem};
use crate::error::{CimtError, Result};
use crate::lubrication::thermal::SolidThermal;
use crate::lubrication::{LimitingShear, Lubricant};

impl LubricantSection {
    /// The solver's [`Lubricant`] of this section (keys: viscosity -> eta0, roelands_z /
    /// pressure_viscosity_coeff -> z, temperature_viscosity_coeff / roelands_s0 -> S0,
    /// temperature -> t0, density -> rho0, density_c1/c2 -> Dowson–Higginson A/B,
    /// eyring_stress -> tau0, limiting_shear_coeff / limiting_shear_stress -> limiting shear,
    /// boundary_friction -> mu_b, thermal_conductivity, specific_heat).
    ///
    /// Both limiting-shear keys together (the smaller of the two) is not implemented in the
    /// line solver: that is an error naming `lubricant.limiting_shear_stress`.
    pub fn lubricant_model(&self) -> Result<Lubricant> {
        let limiting_shear = match (self.limiting_shear_coeff, self.limiting_shear_stress) {
            (Some(lambda), None) => LimitingShear::Proportional { lambda },
            (None, Some(tau_l)) => LimitingShear::Constant { tau_l },
            (None, None) => LimitingShear::None,
            (Some(_), Some(_)) => {
                return Err(CimtError::invalid(
                    "lubricant.limiting_shear_stress",
                    "given together with limiting_shear_coeff",
                    "one of limiting_shear_coeff, limiting_shear_stress (the smaller of the \
                     two is not implemented yet)",
                ));
            }
        };
        let l = Lubricant {
            eta0: self.viscosity,
            roelands_z: self.roelands_z(),
            roelands_s0: self.roelands_s0(),
            roelands_p0: self.roelands_p0,
            t0: self.temperature,
            rho0: self.density,
            dh_a: self.density_c1,
            dh_b: self.density_c2,
            tau0: self.eyring_stress,
            limiting_shear,
            mu_boundary: self.boundary_friction,
            conductivity: self.thermal_conductivity,
            specific_heat: self.specific_heat,
            ..Lubricant::default()
        };
        l.validate()?;
        Ok(l)
    }
}

impl Problem {
    /// Thermal properties of the pinion (0) and gear (1) solids from `[material]`, or the
    /// library's steel defaults without that section.
    pub fn solid_thermal(&self) -> [SolidThermal; 2] {
        match &self.material {
            Some(m) => [0, 1].map(|i| SolidThermal {
                density: m.density.get(i),
                specific_heat: m.specific_heat.get(i),
                conductivity: m.thermal_conductivity.get(i),
            }),
            None => [SolidThermal::default(); 2],
        }
    }

    /// Which flanks carry the texture: (pinion, gear).
    pub fn textured_flanks(&self) -> (bool, bool) {
        match self.texture.flanks {
            Flanks::Both => (true, true),
            Flanks::Pinion => (true, false),
            Flanks::Gear => (false, true),
        }
    }

    /// Composite texture `delta` (m, positive = deeper gap) on `nodes` grid nodes of spacing
    /// `dx` (m) from `x0` (m, the first node in the contact's coordinates): minus the sum of
    /// the textured flanks' height profiles, each generated on the grid (pinion with `seed`,
    /// gear with `seed + 1`; a deterministic pattern placed in the contact's coordinates,
    /// [`crate::texture::TextureSpec::generate_at`]). All zeros for a smooth problem.
    pub fn composite_texture(&self, nodes: usize, dx: f64, x0: f64, seed: u64) -> Result<Vec<f64>> {
        let (p, g) = self.textured_flanks();
        let mut delta = vec![0.0; nodes];
        for (on, sd) in [(p, seed), (g, seed.wrapping_add(1))] {
            if on {
                let surf = self
                    .texture
                    .spec
                    .generate_at(nodes, 1, dx, dx, sd, [x0, 0.0])?;
                for (d, z) in delta.iter_mut().zip(&surf.heights) {
                    *d -= z;
                }
            }
        }
        Ok(delta)
    }
}
