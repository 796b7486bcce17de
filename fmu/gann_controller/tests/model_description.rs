//! The committed modeldescription/GannController.xml,
//! modeldescription/fmi3/GannController.xml and the parameters' paper symbols
//! modeldescription/GannController.symbols are the ones the declaration
//! generates. `UPDATE_MODEL_DESCRIPTION=1 cargo test -p gann_controller`
//! rewrites them.

use GannController::GannController as Controller;

#[test]
fn model_descriptions_are_current() {
    fmi_layer::validate_variables::<Controller>().unwrap();
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../modeldescription");
    fmi_layer::check_reviewed_copies::<Controller>(dir.as_ref()).unwrap();
}

#[test]
fn parameter_symbols_are_current() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../modeldescription");
    fmi_layer::params::check_reviewed_symbols::<Controller, _>(dir.as_ref(), gann::PARAMS).unwrap();
}
