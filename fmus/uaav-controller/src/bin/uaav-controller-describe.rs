//! Prints this FMU's modelDescription.xml, or with `--doc` its
//! documentation/index.html: fmu-build packs the FMU from these.
fn main() {
    if std::env::args().any(|a| a == "--doc") {
        print!("{}", uaav_controller::documentation_html());
    } else {
        print!("{}", uaav_controller::model_description_xml());
    }
}
