//! Checks of a model's parameter validation against its declaration, for
//! FMUs whose physics names the field at fault and whose FMU layer maps
//! field paths to variable names with a table of `(field path, variable)`.

use fmi2_export::{Causality, Model, Value, Variable};

/// The declared variable `name` of `M`; panics when there is none.
pub fn declared<M: Model>(name: &str) -> &'static Variable<M> {
    M::info()
        .variables
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("{name} is not declared"))
}

/// The variable [`Model::validate`] names when it refuses `m`; panics when
/// it accepts `m` or names no variable.
pub fn refused<M: Model>(m: &M) -> &'static str {
    let e = m.validate().expect_err("should be refused");
    e.variable
        .unwrap_or_else(|| panic!("no variable named: {e}"))
}

/// Checks `table` against the declaration of `M`: every parameter but those
/// in `without_row` has exactly one row (those have none), every row names
/// a declared parameter, and no field path stands twice.
pub fn check_field_table<M: Model>(table: &[(&str, &str)], without_row: &[&str]) {
    for v in M::info()
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Parameter)
    {
        let rows = table.iter().filter(|(_, n)| *n == v.name).count();
        let expected = usize::from(!without_row.contains(&v.name));
        assert_eq!(rows, expected, "{}", v.name);
    }
    for (i, (field, name)) in table.iter().enumerate() {
        assert_eq!(
            declared::<M>(name).causality,
            Causality::Parameter,
            "{name}"
        );
        assert!(table[..i].iter().all(|(f, _)| f != field), "{field} twice");
    }
}

/// Each parameter of `table` made invalid on its own in a default model
/// (a Real set to NaN, an Integer to 0, through its setter, so past the
/// layer's range check; Booleans skipped, either value being valid) is
/// refused naming that very variable. Returns how many were checked.
pub fn check_each_invalid_parameter_is_named<M: Model>(table: &[(&str, &str)]) -> usize {
    let mut checked = 0;
    for &(field, name) in table {
        let mut m = M::default();
        match &declared::<M>(name).value {
            Value::Real { set: Some(set), .. } => set.write(&mut m, f64::NAN),
            Value::Integer { set: Some(set), .. } => set(&mut m, 0),
            Value::Boolean { .. } => continue,
            _ => panic!("{name} ({field}): not a settable Real, Integer or Boolean"),
        }
        assert_eq!(refused(&m), name, "{field}");
        checked += 1;
    }
    checked
}
