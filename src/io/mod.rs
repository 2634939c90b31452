//! Files and their text forms, read into the values the numerical layers take and written
//! from the values they give: CSV tables, the scenario file (`driveline-scenario/1`), the
//! engine file (`engine-model/1`), the vehicle file (`vehicle-model/1`) and
//! frequency lists. The model file is the `model` layer's
//! (its types are the file's), and the run-up's spec file is still read in `frequency::runup`.

pub mod csv;
pub mod engine_file;
mod frequency_list;
pub mod scenario;
pub mod study_file;
pub mod vehicle_file;

pub use engine_file::EngineFile;
pub use frequency_list::parse_frequencies;
pub use vehicle_file::VehicleFile;
