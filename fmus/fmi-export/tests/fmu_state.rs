//! FMU state: get/set/free, overwrite of an existing state, serialisation round trips (also into
//! another instance), corrupt and truncated buffers, too-small serialisation buffers.

mod model;

use fmi_export::ffi::*;
use model::*;

const H: f64 = 0.05;

/// An initialized instance with non-default parameters, stepped `n` times with a varying input.
fn prepared(name: &str, n: usize) -> (Fmu, f64) {
    let mut f = Fmu::new(name);
    assert_eq!(f.set_real(vr::K, 0.7), fmi2OK);
    assert_eq!(f.set_real(vr::X0, -1.3), fmi2OK);
    assert_eq!(f.set_strings(&[vr::LABEL], &["saved"]), fmi2OK);
    f.init(0.0, None);
    let mut t = 0.0;
    for i in 0..n {
        assert_eq!(f.set_real(vr::U, (i as f64 * 0.37).sin() * 3.0), fmi2OK);
        assert_eq!(f.do_step(t, H), fmi2OK);
        t += H;
    }
    (f, t)
}

/// Steps with a varying input and returns bit patterns of (y, x) after each step.
fn continue_run(f: &mut Fmu, t0: f64, n: usize) -> Vec<(u64, u64)> {
    let mut out = Vec::new();
    let mut t = t0;
    for i in 0..n {
        assert_eq!(f.set_real(vr::U, (i as f64 * 0.91).cos() * 2.0), fmi2OK);
        out.extend(f.run(t, H, 1));
        t += H;
    }
    out
}

#[test]
fn get_and_set_fmu_state_reproduce_following_steps_bit_for_bit() {
    let (mut f, t) = prepared("a", 7);
    let mut st: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(f.get_state(&mut st), fmi2OK);
    assert!(!st.is_null());
    let first = continue_run(&mut f, t, 25);
    // Change everything that can be changed, then restore.
    assert_eq!(f.set_real(vr::GAIN, -9.0), fmi2OK);
    assert_eq!(f.set_integer(vr::MODE, 5), fmi2OK);
    assert_eq!(f.set_state(st), fmi2OK);
    assert_eq!(f.real(vr::GAIN), DEFAULT_GAIN);
    assert_eq!(f.integer(vr::MODE), 0);
    assert_eq!(f.integer(vr::STEPS), 7);
    let second = continue_run(&mut f, t, 25);
    assert_eq!(first, second);
    // A state can be set more than once.
    assert_eq!(f.set_state(st), fmi2OK);
    assert_eq!(continue_run(&mut f, t, 25), first);
    assert_eq!(f.free_state(&mut st), fmi2OK);
}

#[test]
fn set_fmu_state_restores_time_and_state_machine_state() {
    let (mut f, t) = prepared("a", 3);
    let mut st: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(f.get_state(&mut st), fmi2OK);
    continue_run(&mut f, t, 2);
    assert_eq!(f.terminate(), fmi2OK);
    assert_eq!(f.set_state(st), fmi2OK);
    // Back in StepComplete at time t.
    assert_eq!(f.get_real_status(FMI2_LAST_SUCCESSFUL_TIME), (fmi2OK, t));
    assert_eq!(f.do_step(t, H), fmi2OK, "{}", f.log.dump());
    assert_eq!(f.free_state(&mut st), fmi2OK);
}

#[test]
fn get_fmu_state_with_existing_state_overwrites_it() {
    let (mut f, t) = prepared("a", 2);
    let mut st: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(f.get_state(&mut st), fmi2OK);
    let old_ptr = st;
    let later = continue_run(&mut f, t, 4);
    let t2 = t + 4.0 * H;
    // Overwrite with the later state: same pointer, new content.
    assert_eq!(f.get_state(&mut st), fmi2OK);
    assert_eq!(st, old_ptr);
    let expected = continue_run(&mut f, t2, 5);
    assert_eq!(f.set_state(st), fmi2OK);
    assert_eq!(f.integer(vr::STEPS), 6);
    assert_eq!(continue_run(&mut f, t2, 5), expected);
    assert_ne!(later, expected);
    assert_eq!(f.free_state(&mut st), fmi2OK);
}

#[test]
fn free_fmu_state_sets_pointer_to_null_and_accepts_null_state() {
    let mut f = Fmu::initialized("a");
    let mut st: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(f.get_state(&mut st), fmi2OK);
    assert!(!st.is_null());
    assert_eq!(f.free_state(&mut st), fmi2OK);
    assert!(st.is_null());
    // Freeing a NULL state is a no-op.
    assert_eq!(f.free_state(&mut st), fmi2OK);
    // NULL pointer-to-state is an error.
    assert_eq!(unsafe { api::fmi2FreeFMUstate(f.c, std::ptr::null_mut()) }, fmi2Error);
    f.log.expect(fmi2Error, &["fmi2FreeFMUstate", "NULL"]);
}

#[test]
fn get_and_set_fmu_state_reject_null_pointers() {
    let mut f = Fmu::initialized("a");
    assert_eq!(unsafe { api::fmi2GetFMUstate(f.c, std::ptr::null_mut()) }, fmi2Error);
    f.log.expect(fmi2Error, &["fmi2GetFMUstate", "NULL"]);
    assert_eq!(f.set_state(std::ptr::null_mut()), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SetFMUstate", "NULL"]);
    assert_eq!(f.do_step(0.0, H), fmi2OK);
}

#[test]
fn fmu_state_can_be_taken_in_instantiated_state_and_restored_after_steps() {
    let mut f = Fmu::new("a");
    assert_eq!(f.set_real(vr::K, 3.0), fmi2OK);
    let mut st: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(f.get_state(&mut st), fmi2OK);
    f.init(0.0, None);
    let a = f.run(0.0, H, 5);
    assert_eq!(f.set_state(st), fmi2OK);
    // Back in Instantiated: Get forbidden, init works, same trajectory.
    assert_eq!(f.get_reals(&[vr::X]).0, fmi2Error);
    f.init(0.0, None);
    assert_eq!(f.real(vr::K), 3.0);
    assert_eq!(f.run(0.0, H, 5), a);
    assert_eq!(f.free_state(&mut st), fmi2OK);
}

#[test]
fn serialize_and_deserialize_round_trip_bit_for_bit() {
    let (mut f, t) = prepared("a", 9);
    let mut st: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(f.get_state(&mut st), fmi2OK);
    let bytes = f.serialize(st);
    assert!(!bytes.is_empty());
    let expected = continue_run(&mut f, t, 30);

    let mut back: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(f.deserialize(&bytes, &mut back), fmi2OK, "{}", f.log.dump());
    assert!(!back.is_null());
    assert_ne!(back, st);
    // Re-serialising the deserialised state gives the same bytes.
    assert_eq!(f.serialize(back), bytes);
    assert_eq!(f.set_state(back), fmi2OK);
    assert_eq!(continue_run(&mut f, t, 30), expected);
    assert_eq!(f.free_state(&mut st), fmi2OK);
    assert_eq!(f.free_state(&mut back), fmi2OK);
}

#[test]
fn serialized_state_restores_into_a_different_instance_bit_for_bit() {
    let (mut a, t) = prepared("source", 11);
    let mut st: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(a.get_state(&mut st), fmi2OK);
    let bytes = a.serialize(st);
    let expected = continue_run(&mut a, t, 30);
    assert_eq!(a.free_state(&mut st), fmi2OK);
    drop(a); // the serialised bytes do not depend on the source instance

    // A fresh instance, not even initialized, with other parameters.
    let mut b = Fmu::new("target");
    assert_eq!(b.set_real(vr::K, 42.0), fmi2OK);
    let mut bs: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(b.deserialize(&bytes, &mut bs), fmi2OK, "{}", b.log.dump());
    assert_eq!(b.set_state(bs), fmi2OK);
    assert_eq!(b.real(vr::K), 0.7);
    assert_eq!(b.get_strings(&[vr::LABEL]).1[0].as_deref(), Some("saved"));
    assert_eq!(continue_run(&mut b, t, 30), expected);
    assert_eq!(b.free_state(&mut bs), fmi2OK);
}

#[test]
fn deserialize_into_existing_state_overwrites_it() {
    let (mut f, t) = prepared("a", 4);
    let mut st: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(f.get_state(&mut st), fmi2OK);
    let bytes = f.serialize(st);
    let expected = continue_run(&mut f, t, 6);
    let mut other: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(f.get_state(&mut other), fmi2OK); // a later state
    let p = other;
    assert_eq!(f.deserialize(&bytes, &mut other), fmi2OK);
    assert_eq!(other, p);
    assert_eq!(f.set_state(other), fmi2OK);
    assert_eq!(continue_run(&mut f, t, 6), expected);
    assert_eq!(f.free_state(&mut st), fmi2OK);
    assert_eq!(f.free_state(&mut other), fmi2OK);
}

#[test]
fn deserializing_garbage_bytes_is_error_without_crash() {
    let mut f = Fmu::initialized("a");
    let mut st: fmi2FMUstate = std::ptr::null_mut();
    // Not our tag.
    let garbage: Vec<u8> = (0..200u32).map(|i| (i.wrapping_mul(2654435761) >> 13) as u8).collect();
    assert_eq!(f.deserialize(&garbage, &mut st), fmi2Error);
    f.log
        .expect(fmi2Error, &["fmi2DeSerializeFMUstate", "200 bytes", "not a serialized state", "ConformanceTestModel"]);
    assert!(st.is_null());
    // Empty buffer.
    assert_eq!(f.deserialize(&[], &mut st), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2DeSerializeFMUstate", "0 bytes"]);
    // Our tag followed by garbage, of many lengths (includes huge length prefixes, bad enum tags).
    let mut s0: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(f.get_state(&mut s0), fmi2OK);
    let good = f.serialize(s0);
    for len in [8usize, 9, 16, 40, 200, 5000] {
        let mut b = good[..8].to_vec();
        b.extend(garbage.iter().cycle().take(len - 8).map(|x| x | 0x80));
        let s = f.deserialize(&b, &mut st);
        assert_eq!(s, fmi2Error, "len {len}");
        assert!(st.is_null());
    }
    f.log.expect(fmi2Error, &["fmi2DeSerializeFMUstate", "corrupt state"]);
    // A well-formed buffer whose String length prefix (label, after 3 f64, 1 i32, 1 bool) claims
    // an enormous length: refused, without trying to allocate it.
    let label_len_at = 8 + 3 * 8 + 4 + 1;
    assert_eq!(&good[label_len_at..label_len_at + 8], &(DEFAULT_LABEL.len() as u64).to_le_bytes());
    let mut huge = good.clone();
    huge[label_len_at..label_len_at + 8].copy_from_slice(&(u64::MAX - 15).to_le_bytes());
    assert_eq!(f.deserialize(&huge, &mut st), fmi2Error);
    assert!(st.is_null());
    // Single-byte corruption anywhere after the tag (bad bool, bad FsmState discriminant, bad
    // Option tag, odd floats): fmi2OK or fmi2Error, never a crash.
    for i in 8..good.len() {
        let mut b = good.clone();
        b[i] = 0xFF;
        let s = f.deserialize(&b, &mut st);
        assert!(matches!(s, fmi2OK | fmi2Error), "byte {i}: {s:?}");
        if s == fmi2OK {
            assert_eq!(f.free_state(&mut st), fmi2OK);
        }
        assert!(st.is_null());
    }
    // The instance carries on.
    assert_eq!(f.do_step(0.0, H), fmi2OK);
    assert_eq!(f.free_state(&mut s0), fmi2OK);
}

#[test]
fn deserializing_a_truncated_buffer_is_error_without_crash() {
    let (mut f, _) = prepared("a", 3);
    let mut st: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(f.get_state(&mut st), fmi2OK);
    let bytes = f.serialize(st);
    let mut out: fmi2FMUstate = std::ptr::null_mut();
    for cut in [1, 7, 8, 9, bytes.len() / 2, bytes.len() - 1] {
        assert_eq!(f.deserialize(&bytes[..cut], &mut out), fmi2Error, "cut at {cut}");
        assert!(out.is_null());
    }
    f.log.expect(fmi2Error, &["fmi2DeSerializeFMUstate"]);
    // NULL byte pointer with size > 0.
    assert_eq!(unsafe { api::fmi2DeSerializeFMUstate(f.c, std::ptr::null(), 10, &mut out) }, fmi2Error);
    f.log.expect(fmi2Error, &["fmi2DeSerializeFMUstate", "NULL"]);
    // The full buffer still works.
    assert_eq!(f.deserialize(&bytes, &mut out), fmi2OK);
    assert_eq!(f.free_state(&mut out), fmi2OK);
    assert_eq!(f.free_state(&mut st), fmi2OK);
}

#[test]
fn serializing_into_a_too_small_buffer_is_error() {
    let (mut f, _) = prepared("a", 3);
    let mut st: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(f.get_state(&mut st), fmi2OK);
    let (s, n) = f.serialized_size(st);
    assert_eq!(s, fmi2OK);
    let mut buf = vec![0xAAu8; n + 8];
    assert_eq!(f.serialize_into(st, &mut buf[..n - 1]), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2SerializeFMUstate", &format!("buffer of {} bytes", n - 1), &format!("{n} needed")]);
    // Nothing was written.
    assert!(buf.iter().all(|&b| b == 0xAA));
    // A larger buffer is fine and only n bytes are written.
    assert_eq!(f.serialize_into(st, &mut buf), fmi2OK);
    assert!(buf[n..].iter().all(|&b| b == 0xAA));
    // NULL arguments.
    let mut size = 0usize;
    unsafe {
        assert_eq!(api::fmi2SerializedFMUstateSize(f.c, std::ptr::null_mut(), &mut size), fmi2Error);
        assert_eq!(api::fmi2SerializedFMUstateSize(f.c, st, std::ptr::null_mut()), fmi2Error);
        assert_eq!(api::fmi2SerializeFMUstate(f.c, st, std::ptr::null_mut(), 100), fmi2Error);
    }
    f.log.expect(fmi2Error, &["fmi2SerializeFMUstate", "NULL"]);
    assert_eq!(f.free_state(&mut st), fmi2OK);
}

#[test]
fn deserializing_a_state_with_trailing_bytes_or_a_foreign_tag_is_error() {
    let (mut f, _) = prepared("a", 3);
    let mut st: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(f.get_state(&mut st), fmi2OK);
    let bytes = f.serialize(st);
    let mut out: fmi2FMUstate = std::ptr::null_mut();
    let mut longer = bytes.clone();
    longer.extend_from_slice(&[0, 1, 2]);
    assert_eq!(f.deserialize(&longer, &mut out), fmi2Error);
    assert!(out.is_null());
    f.log.expect(fmi2Error, &["fmi2DeSerializeFMUstate", "exactly one state"]);
    // The tag is derived from the GUID: flipping a tag byte makes it another FMU's state.
    let mut foreign = bytes.clone();
    foreign[0] ^= 0xff;
    assert_eq!(f.deserialize(&foreign, &mut out), fmi2Error);
    f.log.expect(fmi2Error, &["fmi2DeSerializeFMUstate", "not a serialized state"]);
    assert_eq!(f.free_state(&mut st), fmi2OK);
}
