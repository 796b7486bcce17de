//! The committed modeldescription/BimanualPlant.xml,
//! modeldescription/fmi3/BimanualPlant.xml and the parameters' paper symbols
//! modeldescription/BimanualPlant.symbols are the ones the declaration
//! generates. `UPDATE_MODEL_DESCRIPTION=1 cargo test -p bimanual_plant`
//! rewrites them.

use BimanualPlant::BimanualPlant as Plant;

#[test]
fn model_descriptions_are_current() {
    fmi_layer::validate_variables::<Plant>().unwrap();
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../modeldescription");
    fmi_layer::check_reviewed_copies::<Plant>(dir.as_ref()).unwrap();
}

#[test]
fn parameter_symbols_are_current() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../modeldescription");
    fmi_layer::params::check_reviewed_symbols::<Plant, _>(dir.as_ref(), plant::PARAMS).unwrap();
}
