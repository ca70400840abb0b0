//! The report's audio section: the listen table of the WAV files (split from
//! [`super::document`], which assembles the whole report).

use super::data::{AudioSummary, ReportData};
use super::document::{fmt_db, fmt_num, h, missing, p, with_unit, Block};
use crate::metrics::REFERENCE_PRESSURE;

/// The audio section: how the files were made and, per file, its duration, RMS and peak
/// pressure and the common gain.
pub(super) fn audio_blocks(data: &ReportData, out: &mut Vec<Block>) {
    out.push(h(2, "Audio"));
    let Some(a) = &data.audio_summary else {
        out.push(missing("audio"));
        return;
    };
    out.push(p(format!(
        "WAV files, 32-bit float mono at {} Hz, one common gain for all files: sample = {} × \
         pressure in Pa (full scale 1.0 = {} Pa), set so that the loudest steady signal peaks \
         at half of full scale. Each file is the pressure at the receiver over the steady part \
         of the run, once the sound of the whole wheel face has arrived, resampled from the \
         simulation rate with a windowed-sinc low-pass and looped to the pass-by time (at \
         least 3 s): the loop points are at matching phase, joined by a crossfade of up to {} \
         (at most a third of the steady signal) with raised-cosine windows of equal gain.",
        a.sample_rate_hz,
        fmt_num(a.gain_per_pa),
        fmt_num(1.0 / a.gain_per_pa),
        format!("{:.0} ms", 1e3 * a.crossfade_s),
    )));
    out.push(Block::Table {
        headers: [
            "design",
            "file",
            "duration",
            "steady signal",
            "loop period",
            "RMS pressure",
            "RMS level re 20 µPa",
            "peak pressure",
            "gain",
            "peak in file",
        ]
        .map(String::from)
        .to_vec(),
        rows: a.files.iter().map(|f| listen_row(a, f)).collect(),
    });
}

fn listen_row(a: &AudioSummary, f: &super::data::AudioFile) -> Vec<String> {
    let rms_db = if f.rms_pa > 0.0 {
        fmt_db(20.0 * (f.rms_pa / REFERENCE_PRESSURE).log10())
    } else {
        "-".to_string()
    };
    let peak_in_file = a.gain_per_pa * f.peak_pa;
    vec![
        f.label.clone(),
        f.file.clone(),
        with_unit(f.duration_s, "s"),
        with_unit(f.steady_s, "s"),
        if f.loop_s > 0.0 {
            with_unit(f.loop_s, "s")
        } else {
            "-".to_string()
        },
        with_unit(f.rms_pa, "Pa"),
        rms_db,
        with_unit(f.peak_pa, "Pa"),
        with_unit(a.gain_per_pa, "FS/Pa"),
        if peak_in_file > 0.0 {
            format!("{:.1} dBFS", 20.0 * peak_in_file.log10())
        } else {
            "-".to_string()
        },
    ]
}
