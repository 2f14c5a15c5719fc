//! `trainer render`: the GIF decodes with the expected frames, size and frame time; bad input is a clear error; with
//! the feature `rerun`, the recording is read back with Rerun's decoder and holds the expected entities.

use std::path::PathBuf;
use trainer::render::command::{render, RenderRequest, Source};
use trainer::render::gif::panel_height;

fn checkpoint() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/results/ctde_released_60min/model_580.json"))
}

fn out(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name)
}

fn request(seconds: f64) -> RenderRequest {
    RenderRequest {
        checkpoint: checkpoint(),
        compare: Some(Source::ZeroAction),
        seconds,
        command: [0.5, 0.0, 0.0],
        gif: None,
        rerun: None,
        fps: 25,
        width: 160,
        label: None,
    }
}

fn args(list: &[&str]) -> Vec<String> {
    list.iter().map(|s| s.to_string()).collect()
}

#[test]
fn the_gif_decodes_with_the_expected_frames_size_and_frame_time() {
    let path = out("render_test.gif");
    let _ = std::fs::remove_file(&path);
    let mut req = request(0.4);
    req.gif = Some(path.clone());
    let rollouts = render(&req).unwrap();
    assert_eq!(rollouts.len(), 2);
    assert_eq!(rollouts[0].summary.trace.len(), 20, "0.4 s at 50 Hz");

    let (w, h) = (2 * 160usize, panel_height(160) as usize);
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options.read_info(std::fs::File::open(&path).unwrap()).unwrap();
    assert_eq!((decoder.width() as usize, decoder.height() as usize), (w, h));
    // Every frame after the first holds the rectangle that changed (transparent where unchanged): composite them.
    let mut canvas = vec![0u8; 4 * w * h];
    let mut frames = Vec::new();
    while let Some(frame) = decoder.read_next_frame().unwrap() {
        assert_eq!(frame.delay, 4, "25 frames/s: 4 hundredths of a second per frame");
        let (left, top, fw, fh) =
            (frame.left as usize, frame.top as usize, frame.width as usize, frame.height as usize);
        assert!(left + fw <= w && top + fh <= h);
        if frames.is_empty() {
            assert_eq!((fw, fh), (w, h), "the first frame is whole");
        }
        for y in 0..fh {
            for x in 0..fw {
                let px = &frame.buffer[4 * (y * fw + x)..4 * (y * fw + x + 1)];
                if px[3] != 0 {
                    canvas[4 * ((top + y) * w + left + x)..4 * ((top + y) * w + left + x + 1)].copy_from_slice(px);
                }
            }
        }
        frames.push(canvas.clone());
    }
    // 20 policy steps at 2 per frame.
    assert_eq!(frames.len(), 10);
    assert!(frames[0].chunks_exact(4).all(|p| p[3] == 255), "the first frame covers the image");
    // The robots move: the first and last frames differ, and the two panels differ (policy vs zero action).
    assert_ne!(frames[0], frames[9]);
    let row = |f: &[u8], y: usize, x0: usize| f[4 * (y * w + x0)..4 * (y * w + x0 + 160)].to_vec();
    assert!((0..h).any(|y| row(&frames[9], y, 0) != row(&frames[9], y, 160)));
    // The GIF is small: one palette, changed pixels only.
    let bytes = std::fs::metadata(&path).unwrap().len();
    assert!(bytes < 60_000, "{bytes} bytes");
}

#[test]
fn two_checkpoints_side_by_side() {
    // Any second checkpoint: here the same one again, which must replay exactly the same steps.
    let path = out("render_two.gif");
    let mut req = request(0.2);
    req.compare = Some(Source::Checkpoint(checkpoint()));
    req.gif = Some(path.clone());
    req.width = 64;
    let rollouts = render(&req).unwrap();
    assert_eq!(rollouts.len(), 2);
    assert_eq!(rollouts[0].summary.trace, rollouts[1].summary.trace);
    let decoder = gif::DecodeOptions::new().read_info(std::fs::File::open(&path).unwrap()).unwrap();
    assert_eq!((decoder.width() as u32, decoder.height() as u32), (2 * 64, panel_height(64)));
}

#[test]
fn bad_input_is_a_clear_error() {
    let run = |a: &[&str]| trainer::cli::run(&args(a)).unwrap_err();
    let ck = checkpoint();
    let ck = ck.to_str().unwrap();
    let gif = out("bad.gif");
    let gif = gif.to_str().unwrap();
    let e = run(&["render", "--checkpoint", ck, "--gif", gif, "--fps", "0"]);
    assert!(e.contains("--fps \"0\""), "{e}");
    let e = run(&["render", "--checkpoint", ck, "--gif", gif, "--fps", "-5"]);
    assert!(e.contains("--fps \"-5\""), "{e}");
    let e = run(&["render", "--checkpoint", ck, "--gif", gif, "--fps", "30", "--seconds", "0.1"]);
    assert!(e.contains("--fps 30") && e.contains("1, 2, 5, 10, 25, 50"), "{e}");
    let e = run(&["render", "--checkpoint", "no/such/model.json", "--gif", gif]);
    assert!(e.contains("no/such/model.json") && e.contains("no such file"), "{e}");
    let e = run(&["render", "--checkpoint", ck, "--compare", "missing.json", "--gif", gif, "--seconds", "0.1"]);
    assert!(e.contains("missing.json"), "{e}");
    let e = run(&["render", "--checkpoint", ck, "--gif", gif, "--seconds", "-1"]);
    assert!(e.contains("--seconds"), "{e}");
    let e = run(&["render", "--checkpoint", ck]);
    assert!(e.contains("--gif") && e.contains("--rerun"), "{e}");
    let e = run(&["render", "--gif", gif]);
    assert!(e.contains("--checkpoint"), "{e}");
    let e = run(&["render", "--checkpoint", ck, "--gif", gif, "--width", "0"]);
    assert!(e.contains("--width"), "{e}");
    // `play` with --gif is `render`.
    let e = run(&["play", "--checkpoint", ck, "--gif", gif, "--fps", "0"]);
    assert!(e.contains("--fps"), "{e}");
    #[cfg(not(feature = "rerun"))]
    {
        let e = run(&["render", "--checkpoint", ck, "--rerun", "x.rrd"]);
        assert!(e.contains("--features rerun"), "{e}");
    }
}

#[cfg(feature = "rerun")]
#[test]
fn the_rerun_recording_reads_back_with_the_expected_entities() {
    use trainer::render::rerun::read_recording;
    let path = out("render_test.rrd");
    let _ = std::fs::remove_file(&path);
    let mut req = request(0.2);
    req.rerun = Some(path.clone());
    let rollouts = render(&req).unwrap();
    let steps = rollouts[0].summary.trace.len();
    assert_eq!(steps, 10);
    let contents = read_recording(&path).unwrap();
    for clip in ["ctde_released_60min_model_580", "zero_action"] {
        for body in humanoid_dynamics::BODY_NAMES {
            let e = format!("{clip}/robot/{body}");
            assert_eq!(
                contents.step_rows.get(&e),
                Some(&steps),
                "{e}: {:?}",
                contents.step_rows.keys().take(5).collect::<Vec<_>>()
            );
            assert!(contents.archetypes[&e].iter().any(|a| a.ends_with("Transform3D")), "{e}");
        }
        let torso = format!("{clip}/robot/base/base");
        assert!(
            contents.archetypes[&torso].iter().any(|a| a.ends_with("Boxes3D")),
            "{torso}: {:?}",
            contents.archetypes[&torso]
        );
        let shin = format!("{clip}/robot/right_lower_leg/right_lower_leg");
        assert!(contents.archetypes[&shin].iter().any(|a| a.ends_with("Cylinders3D")), "{shin}");
        for e in ["contacts/feet", "contacts/bodies"] {
            let e = format!("{clip}/{e}");
            assert_eq!(contents.step_rows.get(&e), Some(&steps), "{e}");
            assert!(contents.archetypes[&e].iter().any(|a| a.ends_with("Arrows3D")), "{e}");
        }
        for e in ["cam_z/base", "cam_z/legs", "cam_z/arms", "cam_z/total", "command/vx", "command/wz", "velocity/vx"] {
            let e = format!("{clip}/{e}");
            assert_eq!(contents.step_rows.get(&e), Some(&steps), "{e}");
            assert!(contents.archetypes[&e].iter().any(|a| a.ends_with("Scalars")), "{e}");
        }
    }
}
