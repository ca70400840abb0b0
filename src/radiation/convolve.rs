//! FFT overlap-save convolution of each mode's acceleration with its radiation filter,
//! summed over modes in the frequency domain (one inverse FFT per block for all modes).

use std::fmt;
use std::sync::Arc;

use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};

use super::{Complex, RadiationError};

/// Smallest FFT block.
const MIN_FFT_LEN: usize = 256;

/// Per-mode FIR filters `h_m[j]` (delay `offset + j` samples), kept as spectra of one FFT
/// block length. Stored as its spectra ([`StoredFir`]); the FFT plans are made again when read.
#[derive(Clone, serde::Serialize, serde::Deserialize)]
#[serde(into = "StoredFir", from = "StoredFir")]
pub(super) struct ModalFir {
    offset: usize,
    len: usize,
    fft_len: usize,
    modes: usize,
    /// Spectra of the zero-padded taps, scaled by 1/fft_len (the inverse FFT is
    /// unnormalised), mode-major, `fft_len / 2 + 1` bins each.
    spectra: Vec<Complex<f64>>,
    forward: Arc<dyn RealToComplex<f64>>,
    inverse: Arc<dyn ComplexToReal<f64>>,
}

/// What a [`ModalFir`] is stored as: everything but the FFT plans.
#[derive(serde::Serialize, serde::Deserialize)]
struct StoredFir {
    offset: usize,
    len: usize,
    fft_len: usize,
    modes: usize,
    spectra: Vec<Complex<f64>>,
}

impl From<ModalFir> for StoredFir {
    fn from(f: ModalFir) -> Self {
        Self {
            offset: f.offset,
            len: f.len,
            fft_len: f.fft_len,
            modes: f.modes,
            spectra: f.spectra,
        }
    }
}

impl From<StoredFir> for ModalFir {
    fn from(f: StoredFir) -> Self {
        let mut planner = RealFftPlanner::<f64>::new();
        Self {
            forward: planner.plan_fft_forward(f.fft_len),
            inverse: planner.plan_fft_inverse(f.fft_len),
            offset: f.offset,
            len: f.len,
            fft_len: f.fft_len,
            modes: f.modes,
            spectra: f.spectra,
        }
    }
}

impl fmt::Debug for ModalFir {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("ModalFir")
            .field("offset", &self.offset)
            .field("len", &self.len)
            .field("fft_len", &self.fft_len)
            .field("modes", &self.modes)
            .finish_non_exhaustive()
    }
}

fn fft_error(e: realfft::FftError) -> RadiationError {
    RadiationError::Fft(e.to_string())
}

impl ModalFir {
    /// `taps[m * len + j]`: tap j of mode m.
    pub(super) fn new(
        offset: usize,
        len: usize,
        taps: &[f64],
        modes: usize,
    ) -> Result<Self, RadiationError> {
        // A block four times the filter keeps the overlap (len - 1 samples) a quarter of
        // the FFT work.
        let fft_len = (4 * len).next_power_of_two().max(MIN_FFT_LEN);
        let mut planner = RealFftPlanner::<f64>::new();
        let forward = planner.plan_fft_forward(fft_len);
        let inverse = planner.plan_fft_inverse(fft_len);
        let bins = fft_len / 2 + 1;
        let mut spectra = vec![Complex::new(0.0, 0.0); modes * bins];
        let mut buffer = forward.make_input_vec();
        let scale = 1.0 / fft_len as f64;
        for m in 0..modes {
            buffer.fill(0.0);
            buffer[..len].copy_from_slice(&taps[m * len..][..len]);
            let out = &mut spectra[m * bins..][..bins];
            forward.process(&mut buffer, out).map_err(fft_error)?;
            out.iter_mut().for_each(|c| *c *= scale);
        }
        Ok(Self {
            offset,
            len,
            fft_len,
            modes,
            spectra,
            forward,
            inverse,
        })
    }

    pub(super) fn offset(&self) -> usize {
        self.offset
    }

    pub(super) fn len(&self) -> usize {
        self.len
    }

    /// `p[k] = Σ_m Σ_j h_m[j] a_m[k − offset − j]`, k < n_samples; `accelerations` has
    /// `modes * n_samples` values, mode-major.
    pub(super) fn apply(
        &self,
        accelerations: &[f64],
        n_samples: usize,
    ) -> Result<Vec<f64>, RadiationError> {
        let mut out = vec![0.0; n_samples];
        let wanted = n_samples.saturating_sub(self.offset);
        if wanted == 0 || self.modes == 0 {
            return Ok(out);
        }
        let m_len = self.fft_len;
        let overlap = self.len - 1;
        let step = m_len - overlap;
        let bins = m_len / 2 + 1;
        let mut input = self.forward.make_input_vec();
        let mut spectrum = self.forward.make_output_vec();
        let mut sum = self.inverse.make_input_vec();
        let mut block = self.inverse.make_output_vec();
        let mut scratch_f = self.forward.make_scratch_vec();
        let mut scratch_i = self.inverse.make_scratch_vec();

        let mut start = 0;
        while start < wanted {
            sum.fill(Complex::new(0.0, 0.0));
            // Input samples start - overlap .. start - overlap + m_len (zero outside).
            let first = start as isize - overlap as isize;
            let lo = first.max(0) as usize;
            let hi = ((first + m_len as isize).max(0) as usize).min(n_samples);
            let pad = (lo as isize - first) as usize;
            for m in 0..self.modes {
                let a = &accelerations[m * n_samples..][..n_samples];
                input.fill(0.0);
                if hi > lo {
                    input[pad..pad + (hi - lo)].copy_from_slice(&a[lo..hi]);
                }
                self.forward
                    .process_with_scratch(&mut input, &mut spectrum, &mut scratch_f)
                    .map_err(fft_error)?;
                let h = &self.spectra[m * bins..][..bins];
                for ((s, x), y) in sum.iter_mut().zip(&spectrum).zip(h) {
                    *s += x * y;
                }
            }
            // The sum of real-signal spectra has real DC and Nyquist bins; clear rounding.
            sum[0].im = 0.0;
            sum[bins - 1].im = 0.0;
            self.inverse
                .process_with_scratch(&mut sum, &mut block, &mut scratch_i)
                .map_err(fft_error)?;
            let count = step.min(wanted - start);
            out[self.offset + start..][..count].copy_from_slice(&block[overlap..][..count]);
            start += step;
        }
        Ok(out)
    }
}
