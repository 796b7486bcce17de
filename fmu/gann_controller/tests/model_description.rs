//! The committed modelDescription.xml is the one the binary's variable table
//! generates. `UPDATE_MODEL_DESCRIPTION=1 cargo test -p gann_controller` rewrites it.

use GannController::GannController as Controller;

#[test]
fn model_description_is_current() {
    fmi2::validate_variables::<Controller>().unwrap();
    let xml = fmi2::model_description::<Controller>();
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../modeldescription/GannController.xml");
    if std::env::var_os("UPDATE_MODEL_DESCRIPTION").is_some_and(|v| v == "1") {
        std::fs::write(path, &xml).unwrap();
    }
    let committed = std::fs::read_to_string(path).unwrap_or_default();
    assert!(committed == xml, "{path} is stale: run `UPDATE_MODEL_DESCRIPTION=1 cargo test -p gann_controller`");
}
