//! MP4 videos: RGBA frames converted to I420 ([`super::yuv`]), coded as H.264 by OpenH264
//! (Cisco's source, compiled in; no system library, no ffmpeg) at a constant quantizer, and
//! muxed by the `mp4` crate with a timescale in which every frame's time is a whole number
//! of ticks. Single-threaded coding and zero creation times: the same frames give the same
//! bytes.
//!
//! The muxer seeks back to patch the size of its media box, so the file is assembled in
//! memory ([`Mp4Encoder::finish`] hands the bytes over); the memory is the compressed
//! video's, a few kB a frame, not the frames'.

#[cfg(feature = "mp4")]
use std::io::Cursor;

#[cfg(feature = "mp4")]
use openh264::OpenH264API;
#[cfg(feature = "mp4")]
use openh264::encoder::{
    BitRate, Complexity, Encoder, EncoderConfig, FrameRate, IntraFramePeriod, QpRange,
    RateControlMode, UsageType, VuiConfig,
};
#[cfg(feature = "mp4")]
use openh264::formats::YUVSlices;

use super::EncodeError;
use super::yuv;
use crate::geometry::Rect;

/// The bit rate given to OpenH264's rate control, bits/s: far above what a constant
/// quantizer spends, so it never drops a frame.
#[cfg(feature = "mp4")]
const MAX_BITRATE: u32 = 100_000_000;
/// A key frame at least every this many seconds of playback, so players can seek.
#[cfg(feature = "mp4")]
const KEY_EVERY: f64 = 5.0;

pub use crate::scenario::mp4_quantizer as quantizer;

/// How frames map to MP4 time: `timescale` ticks a second, frame i starts at tick
/// `start(i)`. When the frame rate is a ratio of small whole numbers (any fps × speed /
/// every a scenario writes, 30, 29.97 = 30000/1001, 12.5 …) every frame lasts exactly
/// `ticks` ticks; otherwise the timescale is 90 kHz and starts are rounded to the nearest
/// tick (never drifting).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    pub timescale: u32,
    /// Frames per second of playback.
    pub rate: f64,
    /// Ticks per frame when exact.
    pub ticks: Option<u32>,
}

impl Timing {
    /// The timing of `rate` frames a second (> 0).
    pub fn new(rate: f64) -> Self {
        // rate = n / d with d ≤ 1001: timescale n·m, d·m ticks a frame, with m making the
        // timescale at least 1000 (tools show durations in ms).
        for d in 1..=1001u64 {
            let n = rate * d as f64;
            let rounded = n.round();
            if rounded >= 1.0 && (n - rounded).abs() <= 1e-9 * n.max(1.0) {
                let n = rounded as u64;
                let m = 1000u64.div_ceil(n).max(1);
                if let (Ok(timescale), Ok(ticks)) = (u32::try_from(n * m), u32::try_from(d * m)) {
                    return Self {
                        timescale,
                        rate,
                        ticks: Some(ticks),
                    };
                }
            }
        }
        Self {
            timescale: 90_000,
            rate,
            ticks: None,
        }
    }

    /// The tick at which frame `i` starts.
    pub fn start(&self, i: u64) -> u64 {
        match self.ticks {
            Some(ticks) => i * u64::from(ticks),
            None => (i as f64 * f64::from(self.timescale) / self.rate).round() as u64,
        }
    }
}

/// An MP4 being written, one frame at a time.
#[cfg(feature = "mp4")]
pub struct Mp4Encoder {
    encoder: Encoder,
    muxer: Option<::mp4::Mp4Writer<Cursor<Vec<u8>>>>,
    /// The image's size, px (the video's is [`yuv::even`] of it).
    size: (u32, u32),
    timing: Timing,
    frames: u64,
    /// The frame waiting for its successor's start time (its duration).
    pending: Option<(Vec<u8>, bool)>,
}

#[cfg(feature = "mp4")]
fn failure(reason: impl std::fmt::Display) -> EncodeError {
    EncodeError {
        what: "MP4",
        reason: reason.to_string(),
    }
}

#[cfg(feature = "mp4")]
impl Mp4Encoder {
    /// A video of frames of `size` px, `timing.rate` a second, at `quality` (0–100).
    pub fn new(size: (u32, u32), timing: Timing, quality: u8) -> Result<Self, EncodeError> {
        let qp = quantizer(quality);
        let key_every = (KEY_EVERY * timing.rate).round().clamp(1.0, 1e6) as u32;
        let config = EncoderConfig::new()
            .num_threads(1)
            // Skipping is allowed only to keep OpenH264 from warning on stderr: with a
            // bit rate this high it never skips, and a skipped frame would be an error.
            .skip_frames(true)
            .bitrate(BitRate::from_bps(MAX_BITRATE))
            .max_frame_rate(FrameRate::from_hz(timing.rate as f32))
            .adaptive_quantization(false)
            .rate_control_mode(RateControlMode::Quality)
            .qp(QpRange::new(qp, qp))
            .usage_type(UsageType::CameraVideoRealTime)
            // Background detection codes the still parts of a frame as skipped blocks
            // without transforming them: the spin with a trail codes in 0.52-0.60 s instead
            // of 0.62-0.65 s, 0.6 % smaller, 37.5 dB mean PSNR against the APNG instead of
            // 37.7 (lowest frame 35.8 dB instead of 35.9).
            .background_detection(true)
            .complexity(Complexity::Low)
            .scene_change_detect(true)
            .intra_frame_period(IntraFramePeriod::from_num_frames(key_every))
            .vui(VuiConfig::bt709());
        let encoder =
            Encoder::with_api_config(OpenH264API::from_source(), config).map_err(failure)?;
        Ok(Self {
            encoder,
            muxer: None,
            size,
            timing,
            frames: 0,
            pending: None,
        })
    }

    /// The picture it codes of an opaque RGBA frame of its size (a pure function: frames
    /// may be converted in parallel).
    pub fn picture(&self, rgba: &[u8]) -> yuv::Yuv420 {
        yuv::from_rgba(rgba, self.size)
    }

    /// The picture of an RGBA frame that differs from the frame `base` is the picture of
    /// only inside `window` (left, top, right, bottom px).
    pub(crate) fn picture_from(
        &self,
        base: &yuv::Yuv420,
        rgba: &[u8],
        window: Rect<usize>,
    ) -> yuv::Yuv420 {
        let mut picture = base.clone();
        yuv::update(&mut picture, rgba, self.size, window);
        picture
    }

    /// Codes the next frame, a [`Mp4Encoder::picture`].
    pub fn write(&mut self, picture: &yuv::Yuv420) -> Result<(), EncodeError> {
        let (w, h) = (picture.size.0 as usize, picture.size.1 as usize);
        let source = YUVSlices::new(
            (&picture.y, &picture.u, &picture.v),
            (w, h),
            (w, w / 2, w / 2),
        );
        let stream = self.encoder.encode(&source).map_err(failure)?;
        let (mut sps, mut pps, mut sample, mut key) = (None, None, Vec::new(), false);
        for l in 0..stream.num_layers() {
            let Some(layer) = stream.layer(l) else {
                continue;
            };
            for n in 0..layer.nal_count() {
                let Some(nal) = layer.nal_unit(n).map(without_start_code) else {
                    continue;
                };
                match nal.first().map(|b| b & 0x1f) {
                    Some(7) => sps = Some(nal.to_vec()),
                    Some(8) => pps = Some(nal.to_vec()),
                    Some(kind) => {
                        key |= kind == 5;
                        sample.extend_from_slice(&(nal.len() as u32).to_be_bytes());
                        sample.extend_from_slice(nal);
                    }
                    None => {}
                }
            }
        }
        if sample.is_empty() {
            return Err(failure(format!(
                "the H.264 coder gave no picture for frame {}",
                self.frames + 1
            )));
        }
        if self.muxer.is_none() {
            let (Some(sps), Some(pps)) = (sps, pps) else {
                return Err(failure("the first H.264 picture has no SPS/PPS"));
            };
            self.muxer = Some(self.start_muxer(picture.size, sps, pps)?);
        }
        self.flush_pending()?;
        self.pending = Some((sample, key));
        Ok(())
    }

    fn start_muxer(
        &self,
        size: (u32, u32),
        sps: Vec<u8>,
        pps: Vec<u8>,
    ) -> Result<::mp4::Mp4Writer<Cursor<Vec<u8>>>, EncodeError> {
        let brand = |s: &str| s.parse::<::mp4::FourCC>().map_err(failure);
        let config = ::mp4::Mp4Config {
            major_brand: brand("isom")?,
            minor_version: 512,
            compatible_brands: vec![
                brand("isom")?,
                brand("iso2")?,
                brand("avc1")?,
                brand("mp41")?,
            ],
            // The movie's durations in the same ticks as the track's: exact too.
            timescale: self.timing.timescale,
        };
        let mut muxer =
            ::mp4::Mp4Writer::write_start(Cursor::new(Vec::new()), &config).map_err(failure)?;
        let side = |v: u32| u16::try_from(v).map_err(failure);
        muxer
            .add_track(&::mp4::TrackConfig {
                track_type: ::mp4::TrackType::Video,
                timescale: self.timing.timescale,
                language: "und".into(),
                media_conf: ::mp4::MediaConfig::AvcConfig(::mp4::AvcConfig {
                    width: side(size.0)?,
                    height: side(size.1)?,
                    seq_param_set: sps,
                    pic_param_set: pps,
                }),
            })
            .map_err(failure)?;
        Ok(muxer)
    }

    /// Writes the pending frame, now that the next one's start is known.
    fn flush_pending(&mut self) -> Result<(), EncodeError> {
        let (Some((bytes, key)), Some(muxer)) = (self.pending.take(), self.muxer.as_mut()) else {
            return Ok(());
        };
        let start = self.timing.start(self.frames);
        let end = self.timing.start(self.frames + 1);
        let duration = u32::try_from(end - start).map_err(failure)?;
        muxer
            .write_sample(
                1,
                &::mp4::Mp4Sample {
                    start_time: start,
                    duration,
                    rendering_offset: 0,
                    is_sync: key,
                    bytes: ::mp4::Bytes::from(bytes),
                },
            )
            .map_err(failure)?;
        self.frames += 1;
        Ok(())
    }

    /// Frames written.
    pub fn frames(&self) -> u64 {
        self.frames + u64::from(self.pending.is_some())
    }

    /// The MP4's bytes.
    pub fn finish(mut self) -> Result<Vec<u8>, EncodeError> {
        self.flush_pending()?;
        let Some(mut muxer) = self.muxer.take() else {
            return Err(failure("a video needs at least one frame"));
        };
        muxer.write_end().map_err(failure)?;
        Ok(muxer.into_writer().into_inner())
    }
}

/// A NAL unit without its Annex B start code (00 00 01 or 00 00 00 01).
#[cfg(feature = "mp4")]
fn without_start_code(nal: &[u8]) -> &[u8] {
    if nal.starts_with(&[0, 0, 0, 1]) {
        &nal[4..]
    } else if nal.starts_with(&[0, 0, 1]) {
        &nal[3..]
    } else {
        nal
    }
}

/// Without the `mp4` feature there is no coder: [`Mp4Encoder::new`] fails (the scenario
/// check refuses `.mp4` outputs before that), so the other methods are never reached.
#[cfg(not(feature = "mp4"))]
pub struct Mp4Encoder {
    never: std::convert::Infallible,
}

#[cfg(not(feature = "mp4"))]
impl Mp4Encoder {
    pub fn new(_size: (u32, u32), _timing: Timing, _quality: u8) -> Result<Self, EncodeError> {
        Err(EncodeError {
            what: "MP4",
            reason: crate::names::WITHOUT_MP4.into(),
        })
    }

    pub fn picture(&self, _rgba: &[u8]) -> yuv::Yuv420 {
        match self.never {}
    }

    pub(crate) fn picture_from(
        &self,
        _base: &yuv::Yuv420,
        _rgba: &[u8],
        _window: Rect<usize>,
    ) -> yuv::Yuv420 {
        match self.never {}
    }

    pub fn write(&mut self, _picture: &yuv::Yuv420) -> Result<(), EncodeError> {
        match self.never {}
    }

    pub fn frames(&self) -> u64 {
        match self.never {}
    }

    pub fn finish(self) -> Result<Vec<u8>, EncodeError> {
        match self.never {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_frame_time_is_exact() {
        for (rate, timescale, ticks) in [
            (30.0, 1020, 34),
            (60.0, 1020, 17),
            (120.0, 1080, 9),
            (25.0, 1000, 40),
            (7.0, 1001, 143),
            (30000.0 / 1001.0, 30000, 1001),
            (12.5, 1000, 80),
        ] {
            let t = Timing::new(rate);
            assert_eq!((t.timescale, t.ticks), (timescale, Some(ticks)), "{rate}");
            // ticks / timescale = 1 / rate.
            assert!((f64::from(ticks) / f64::from(timescale) - 1.0 / rate).abs() < 1e-15);
        }
        let odd = Timing::new(std::f64::consts::PI);
        assert_eq!((odd.timescale, odd.ticks), (90_000, None));
        assert_eq!(
            odd.start(1000),
            (1000.0 * 90_000.0 / std::f64::consts::PI).round() as u64
        );
    }

    #[test]
    fn quality_maps_onto_the_quantizer() {
        assert_eq!(quantizer(100), 0);
        assert_eq!(quantizer(0), 51);
        assert_eq!(quantizer(70), 15);
    }
}
