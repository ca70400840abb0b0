//! The data files a problem references (`wheel.modal_file`, `track.receptance_file`), read
//! and checked together, so that `check` refuses every file a run would refuse, with the
//! same message, before any component is built.

use std::path::Path;

use super::modal_file::{self, ModalTable};
use super::receptance_file::{self, ImportedReceptance};
use super::{LoadedProblem, ProblemError, Violation};

/// The parsed data files of a problem (each `None` when the problem names none).
#[derive(Debug, Clone, Default)]
pub struct DataFiles {
    /// The text of `wheel.modal_file` (the wheel model parses it again with its patches'
    /// added mass; keeping the text avoids reading the file twice).
    pub modal_text: Option<String>,
    /// The parsed modal file.
    pub modal: Option<ModalTable>,
    /// The parsed receptance file.
    pub receptance: Option<ImportedReceptance>,
}

impl LoadedProblem {
    /// Reads and checks every data file the problem names: each must parse, an imported
    /// wheel must have a face block (its radiation is computed from the face's motion) and a
    /// mode in the band, and an imported receptance must not be zero throughout.
    // ProblemError is the problem layer's one error type (its size is shared by every loader).
    #[allow(clippy::result_large_err)]
    pub fn data_files(&self) -> Result<DataFiles, ProblemError> {
        let modal_text = modal_file::read_modal_text(self)?;
        let modal = match (&modal_text, &self.problem.wheel.modal_file) {
            (Some(text), Some(path)) => {
                let table = modal_file::parse(text).map_err(|e| e.locate(self))?;
                self.check_modal_table(&table, path)?;
                Some(table)
            }
            _ => None,
        };
        let receptance = receptance_file::load(self)?;
        Ok(DataFiles {
            modal_text,
            modal,
            receptance,
        })
    }

    #[allow(clippy::result_large_err)]
    fn check_modal_table(&self, table: &ModalTable, path: &Path) -> Result<(), ProblemError> {
        if table.face_radii.is_empty() {
            return Err(self.invalid(Violation {
                field: "wheel.modal_file".into(),
                expected: "a modal file with its face block (radius_m, mode_1, ...): the \
                           wheel's sound radiation is computed from the face-normal motion"
                    .into(),
                found: format!("{}: a mode block only", path.display()),
            }));
        }
        let lowest = self.problem.wheel.lowest_nodal_diameters;
        let top = self.problem.highest_frequency();
        if !table
            .rows
            .iter()
            .any(|r| r.n >= lowest && r.frequency_hz <= top)
        {
            return Err(self.invalid(no_mode_in_band(lowest, top)));
        }
        Ok(())
    }
}

/// The violation of a wheel without a mode that could squeal: none with at least `lowest`
/// nodal diameters below the band top (Hz). Reported at `wheel.lowest_nodal_diameters`, the
/// key that most often removes them.
pub fn no_mode_in_band(lowest: u32, band_top_hz: f64) -> Violation {
    Violation {
        field: "wheel.lowest_nodal_diameters".into(),
        expected: format!(
            "a wheel with at least one mode of {lowest} or more nodal diameters below the band \
             top {band_top_hz} Hz (nothing else can squeal or radiate)"
        ),
        found: "no such mode".into(),
    }
}
