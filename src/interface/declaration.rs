//! The vehicle's physical parameters as FMI variables, declared once for
//! both FMUs: the plant's own vehicle and the controller's nominal model
//! (docs/design.md §4: "the same physics code as the plant, with its own parameter
//! set").
//!
//! [`vehicle_parameters!`](crate::vehicle_parameters) hands the list to a
//! callback macro of the FMU crate, which turns each entry (and each entry
//! of its own lists of the same shape) into two things:
//!
//! - an `fmi2_export::Variable` bound to its field
//!   ([`parameter_variable!`](crate::parameter_variable));
//! - a row `(field path, FMI name)` of the FMU's table
//!   ([`parameter_field!`](crate::parameter_field)), through which
//!   [`fmi_name`] turns the Rust field path of a
//!   [`ParamError`](crate::physics::ParamError) into the name of the
//!   variable the master set.
//!
//! Both come from the same entry, so a declared parameter cannot lack its
//! row. An entry is one of
//!
//! - `(real, "name", Variability, "unit", min, max, "description", [field path])`
//! - `(count, "name", min, "description", [field path])` (a `usize` resolution)
//! - `(switch, "name", Variability, "description", [field path])` (a `bool`)
//!
//! where the field path is the place of the value in the validated struct
//! (a [`PlantParams`](crate::physics::PlantParams) for this list), written
//! as [`ParamError::field`](crate::physics::ParamError::field) spells it
//! (`vehicle.i_x`, `vehicle.linear_damping_water[0]`). The names are the
//! dotted FMI names. The macros are exported at the crate root
//! (`uaav::vehicle_parameters!`, ...); the FMU crate must depend on
//! `fmi2-export`.

/// Calls `$callback!($($args)*, [entries...])` with every vehicle,
/// environment and slice-resolution parameter of [`PlantParams`](crate::physics::PlantParams).
#[macro_export]
macro_rules! vehicle_parameters {
    ($callback:ident!($($args:tt)*)) => {
        $callback!($($args)*, [
    // --- vehicle ----------------------------------------------------------
            (real, "vehicle.mass", Fixed, "kg", Some(0.0), None, "Mass m (eq 4)", [vehicle.mass]),
            (real, "vehicle.Ix", Fixed, "kg.m2", Some(0.0), None, "Moment of inertia about body x, about the body origin (eq 4)", [vehicle.i_x]),
            (real, "vehicle.Iy", Fixed, "kg.m2", Some(0.0), None, "Moment of inertia about body y (eq 4)", [vehicle.i_y]),
            (real, "vehicle.Iz", Fixed, "kg.m2", Some(0.0), None, "Moment of inertia about body z (eq 4)", [vehicle.i_z]),
            (real, "vehicle.Ixy", Fixed, "kg.m2", None, None, "Product of inertia I_xy (enters eq 4 as -I_xy)", [vehicle.i_xy]),
            (real, "vehicle.Ixz", Fixed, "kg.m2", None, None, "Product of inertia I_xz (enters eq 4 as -I_xz)", [vehicle.i_xz]),
            (real, "vehicle.Iyz", Fixed, "kg.m2", None, None, "Product of inertia I_yz (enters eq 4 as -I_yz)", [vehicle.i_yz]),
            (real, "vehicle.xG", Fixed, "m", None, None, "Centre of gravity x_G from the body origin", [vehicle.x_g]),
            (real, "vehicle.yG", Fixed, "m", None, None, "Centre of gravity y_G from the body origin", [vehicle.y_g]),
            (real, "vehicle.zG", Fixed, "m", None, None, "Centre of gravity z_G from the body origin (positive below the hull axis)", [vehicle.z_g]),
            (real, "vehicle.radius", Fixed, "m", Some(0.0), None, "Hull radius R", [vehicle.radius]),
            (real, "vehicle.lu", Fixed, "m", Some(0.0), None, "l_u: body origin to the nose end of the hull", [vehicle.l_u]),
            (real, "vehicle.ld", Fixed, "m", Some(0.0), None, "l_d: body origin to the tail end of the hull", [vehicle.l_d]),
            (real, "vehicle.wingSpan", Fixed, "m", Some(0.0), None, "Wing span tip to tip, including the part inside the hull (<= 2R: no wings)", [vehicle.wing_span]),
            (real, "vehicle.wingChord", Fixed, "m", Some(0.0), None, "Wing chord", [vehicle.wing_chord]),
            (real, "vehicle.wingThickness", Fixed, "m", Some(0.0), None, "Wing thickness", [vehicle.wing_thickness]),
            (real, "vehicle.wingX", Fixed, "m", None, None, "Body x of the wing mid-chord line", [vehicle.wing_x]),
            (real, "vehicle.wingZ", Fixed, "m", None, None, "Body z of the wing mid-plane", [vehicle.wing_z]),
            (real, "vehicle.addedMassSurge", Fixed, "1", Some(0.0), None, "Surge added mass as a fraction of the displaced mass of the wetted hull", [vehicle.added_mass_surge]),
            (real, "vehicle.cdAxial", Fixed, "1", Some(0.0), None, "Axial drag coefficient of the hull on its frontal area pi R^2", [vehicle.cd_axial]),
            (real, "vehicle.cdCrossflow", Fixed, "1", Some(0.0), None, "Cross-flow drag coefficient of the hull on its diameter, per unit length", [vehicle.cd_crossflow]),
            (real, "vehicle.wingCd0", Fixed, "1", Some(0.0), None, "Wing zero-lift drag coefficient C_D0", [vehicle.wing_cd0]),
            (real, "vehicle.wingCd90", Fixed, "1", Some(0.0), None, "Wing flat-plate drag at 90 deg angle of attack (C_D90 sin^2 alpha)", [vehicle.wing_cd90]),
            (real, "vehicle.wingOswald", Fixed, "1", Some(0.0), Some(1.0), "Oswald efficiency e of the induced drag C_L^2/(pi e AR)", [vehicle.wing_oswald]),
            (real, "vehicle.wingLiftScale", Fixed, "1", Some(0.0), None, "Factor on the lift-curve slope 2 pi AR/(AR + 2); 0 switches lift off", [vehicle.wing_lift_scale]),
            (real, "vehicle.linearDampingWater.u", Fixed, "N.s/m", Some(0.0), None, "Linear surge damping in water", [vehicle.linear_damping_water[0]]),
            (real, "vehicle.linearDampingWater.v", Fixed, "N.s/m", Some(0.0), None, "Linear sway damping in water", [vehicle.linear_damping_water[1]]),
            (real, "vehicle.linearDampingWater.w", Fixed, "N.s/m", Some(0.0), None, "Linear heave damping in water", [vehicle.linear_damping_water[2]]),
            (real, "vehicle.linearDampingWater.p", Fixed, "N.m.s", Some(0.0), None, "Linear roll damping in water", [vehicle.linear_damping_water[3]]),
            (real, "vehicle.linearDampingWater.q", Fixed, "N.m.s", Some(0.0), None, "Linear pitch damping in water", [vehicle.linear_damping_water[4]]),
            (real, "vehicle.linearDampingWater.r", Fixed, "N.m.s", Some(0.0), None, "Linear yaw damping in water", [vehicle.linear_damping_water[5]]),
            (real, "vehicle.linearDampingAir.u", Fixed, "N.s/m", Some(0.0), None, "Linear surge damping in air (blended with water by lambda)", [vehicle.linear_damping_air[0]]),
            (real, "vehicle.linearDampingAir.v", Fixed, "N.s/m", Some(0.0), None, "Linear sway damping in air", [vehicle.linear_damping_air[1]]),
            (real, "vehicle.linearDampingAir.w", Fixed, "N.s/m", Some(0.0), None, "Linear heave damping in air", [vehicle.linear_damping_air[2]]),
            (real, "vehicle.linearDampingAir.p", Fixed, "N.m.s", Some(0.0), None, "Linear roll damping in air", [vehicle.linear_damping_air[3]]),
            (real, "vehicle.linearDampingAir.q", Fixed, "N.m.s", Some(0.0), None, "Linear pitch damping in air", [vehicle.linear_damping_air[4]]),
            (real, "vehicle.linearDampingAir.r", Fixed, "N.m.s", Some(0.0), None, "Linear yaw damping in air", [vehicle.linear_damping_air[5]]),
    // --- environment ------------------------------------------------------
            (real, "environment.rhoWater", Fixed, "kg/m3", Some(0.0), None, "Water density rho_w", [environment.rho_water]),
            (real, "environment.rhoAir", Fixed, "kg/m3", Some(0.0), None, "Air density rho_air", [environment.rho_air]),
            (real, "environment.gravity", Fixed, "m/s2", Some(0.0), None, "Gravitational acceleration g", [environment.gravity]),
            (count, "numerics.hullSlices", 1, "Axial hull slices of the immersion, added-mass, drag and wave-load integrals", [numerics.hull_slices]),
            (count, "numerics.wingStrips", 1, "Span strips per wing (immersion, added mass, lift and wave load)", [numerics.wing_strips]),
        ]);
    };
}

/// One entry of [`vehicle_parameters!`](crate::vehicle_parameters) (or an
/// FMU's own list of the same shape) as an `fmi2_export::Variable<$model>`
/// expression: a parameter named `$prefix` + name, bound to the field
/// `$model.$root.$path`. The calling crate must depend on `fmi2-export`.
#[macro_export]
macro_rules! parameter_variable {
    ($model:ty, [$($root:tt)+], $prefix:literal,
     (real, $name:literal, $var:ident, $unit:literal, $min:expr, $max:expr, $desc:literal, [$($path:tt)+])) => {
        ::fmi2_export::Variable {
            name: concat!($prefix, $name),
            description: $desc,
            causality: ::fmi2_export::Causality::Parameter,
            variability: ::fmi2_export::Variability::$var,
            initial: None,
            value: ::fmi2_export::Value::Real {
                unit: Some($unit),
                display_unit: None,
                min: $min,
                max: $max,
                get: ::fmi2_export::RealGet::Value(|m: &$model| m.$($root)+.$($path)+),
                set: Some(::fmi2_export::RealSet::Value(
                    |m: &mut $model, v: f64| m.$($root)+.$($path)+ = v,
                )),
            },
            depends_on: &[],
        }
    };
    ($model:ty, [$($root:tt)+], $prefix:literal,
     (count, $name:literal, $min:expr, $desc:literal, [$($path:tt)+])) => {
        ::fmi2_export::Variable {
            name: concat!($prefix, $name),
            description: $desc,
            causality: ::fmi2_export::Causality::Parameter,
            variability: ::fmi2_export::Variability::Fixed,
            initial: None,
            value: ::fmi2_export::Value::Integer {
                min: Some($min),
                max: Some($crate::physics::params::MAX_RESOLUTION as i32),
                get: |m: &$model| m.$($root)+.$($path)+ as i32,
                set: Some(|m: &mut $model, v: i32| m.$($root)+.$($path)+ = v as usize),
            },
            depends_on: &[],
        }
    };
    ($model:ty, [$($root:tt)+], $prefix:literal,
     (switch, $name:literal, $var:ident, $desc:literal, [$($path:tt)+])) => {
        ::fmi2_export::Variable {
            name: concat!($prefix, $name),
            description: $desc,
            causality: ::fmi2_export::Causality::Parameter,
            variability: ::fmi2_export::Variability::$var,
            initial: None,
            value: ::fmi2_export::Value::Boolean {
                get: |m: &$model| m.$($root)+.$($path)+,
                set: Some(|m: &mut $model, v: bool| m.$($root)+.$($path)+ = v),
            },
            depends_on: &[],
        }
    };
}

/// One entry of [`vehicle_parameters!`](crate::vehicle_parameters) (or an
/// FMU's own list of the same shape) as a row `(field path, FMI name)` of
/// the FMU's field table: the entry's field path after `$field_prefix`,
/// spelt as [`ParamError::field`](crate::physics::ParamError::field) spells
/// it, and the variable name `$prefix` + name that
/// [`parameter_variable!`](crate::parameter_variable) declares for the same
/// entry. `$field_prefix` is the path from the struct the FMU validates to
/// the struct the list's paths start from (`"nominal."` for the
/// controller's nominal plant, else `""`).
#[macro_export]
macro_rules! parameter_field {
    (@row $field_prefix:literal, $prefix:literal, $name:literal, [$($path:tt)+]) => {
        // Token by token, so that the text has no whitespace whatever the
        // spacing the tokens carry from where they were written.
        (concat!($field_prefix, $(stringify!($path)),+), concat!($prefix, $name))
    };
    ($field_prefix:literal, $prefix:literal,
     (real, $name:literal, $var:ident, $unit:literal, $min:expr, $max:expr, $desc:literal, [$($path:tt)+])) => {
        $crate::parameter_field!(@row $field_prefix, $prefix, $name, [$($path)+])
    };
    ($field_prefix:literal, $prefix:literal,
     (count, $name:literal, $min:expr, $desc:literal, [$($path:tt)+])) => {
        $crate::parameter_field!(@row $field_prefix, $prefix, $name, [$($path)+])
    };
    ($field_prefix:literal, $prefix:literal,
     (switch, $name:literal, $var:ident, $desc:literal, [$($path:tt)+])) => {
        $crate::parameter_field!(@row $field_prefix, $prefix, $name, [$($path)+])
    };
}

/// The FMI name that `table` (an FMU's rows of
/// [`parameter_field!`](crate::parameter_field)) gives the field path
/// `field` of a [`ParamError`](crate::physics::ParamError); `None` if the
/// table has no row for it.
pub fn fmi_name(table: &[(&str, &'static str)], field: &str) -> Option<&'static str> {
    table
        .iter()
        .find(|(path, _)| *path == field)
        .map(|&(_, name)| name)
}

/// The `<UnitDefinitions>` of both FMUs, as a
/// `&'static [fmi2_export::UnitDefinition]` expression (SI base exponents of
/// kg, m, s, A, K, mol, cd, rad). The calling crate must depend on
/// `fmi2-export`.
#[macro_export]
macro_rules! unit_definitions {
    () => {
        $crate::unit_definitions!(@list
            ("1", [0, 0, 0, 0, 0, 0, 0, 0], []),
            ("m", [0, 1, 0, 0, 0, 0, 0, 0], []),
            ("s", [0, 0, 1, 0, 0, 0, 0, 0], []),
            ("1/s", [0, 0, -1, 0, 0, 0, 0, 0], []),
            ("kg", [1, 0, 0, 0, 0, 0, 0, 0], []),
            ("rad", [0, 0, 0, 0, 0, 0, 0, 1], [("deg", 57.295_779_513_082_32, 0.0)]),
            ("m/s", [0, 1, -1, 0, 0, 0, 0, 0], []),
            ("rad/s", [0, 0, -1, 0, 0, 0, 0, 1], [("deg/s", 57.295_779_513_082_32, 0.0)]),
            ("m/s2", [0, 1, -2, 0, 0, 0, 0, 0], []),
            ("rad/s2", [0, 0, -2, 0, 0, 0, 0, 1], []),
            ("N", [1, 1, -2, 0, 0, 0, 0, 0], []),
            ("N.m", [1, 2, -2, 0, 0, 0, 0, 0], []),
            ("N.m/rad", [1, 2, -2, 0, 0, 0, 0, -1], []),
            ("N.m.s/rad", [1, 2, -1, 0, 0, 0, 0, -1], []),
            ("kg.m2", [1, 2, 0, 0, 0, 0, 0, 0], []),
            ("kg/m3", [1, -3, 0, 0, 0, 0, 0, 0], []),
            ("N.s/m", [1, 0, -1, 0, 0, 0, 0, 0], []),
            ("N.m.s", [1, 2, -1, 0, 0, 0, 0, 0], []),
            ("N.s2/m2", [1, -1, 0, 0, 0, 0, 0, 0], [])
        )
    };
    (@list $(($name:literal, $base:expr, [$($display:expr),*])),*) => {
        &[$(::fmi2_export::UnitDefinition { name: $name, base: $base, display: &[$($display),*] }),*]
    };
}
