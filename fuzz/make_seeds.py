#!/usr/bin/env python3
"""Regenerates the committed seed corpora in fuzz/corpus/<target>/ from readable
definitions (the byte layouts follow each fuzz_<target>.cpp). Run from anywhere:
    python3 fuzz/make_seeds.py
Existing seeds with the same names are overwritten; others are left alone."""
import json
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def put(target, name, data):
    d = os.path.join(HERE, "corpus", target)
    os.makedirs(d, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


# ---------------------------------------------------------------- slcan (text) ---------
put("slcan", "std_frame", b"\x00t1238AABBCCDD11223344\r")
put("slcan", "std_dlc4", b"\x00t1234AABBCCDD\r")
put("slcan", "ext_frame", b"\x00T1FFFFFFF2DEAD\r")
put("slcan", "remote", b"\x00r1230\rR000001238\r")
put("slcan", "timestamp", b"\x00t1112AABB1A2B\r")
put("slcan", "acks_and_bel", b"\x03\rz\rZ\r\a\r")
put("slcan", "split_crlf", b"\x05t2218000000000000\r\nt3118000102030405\r\n")
put("slcan", "malformed", b"\x01t12\rtXYZ1AA\rt1239\rT2000000001AA\rq\r" + b"t" * 70 + b"\r")
put("slcan", "agilex_feedback",
    b"\x00t2118000100F000000001\rt221801F4006400000000\rt3118000003E8000003E8\r")

# ---------------------------------------------------------------- CAN frames -----------
def frame(sel, dlc, data, flags_hi=0):
    data = bytes(data) + bytes(8 - len(data))
    return bytes([sel, flags_hi | dlc]) + data[:8]


# AgileX: [mode] then per frame [sel][flags][8 data][step]; sel indexes fuzz_agilex Ids().
AG = {0x111: 0, 0x211: 5, 0x221: 6, 0x311: 15, 0x251: 9, 0x421: 16, 0x241: 8, 0x151: 4}
def ag(idv, data, step=0x02, dlc=8):
    return frame(AG[idv], dlc, data) + bytes([step])

normal = ag(0x211, [0x00, 0x01, 0x00, 0xF0, 0x00, 0x00, 0x00, 0x01])
put("agilex_decode", "status_can_mode", b"\x00" + normal)
put("agilex_decode", "feedback_cycle", b"\x02" + normal +
    ag(0x221, [0x01, 0xF4, 0x00, 0x64, 0x00, 0x00, 0x00, 0x00]) +
    ag(0x311, [0x00, 0x00, 0x03, 0xE8, 0x00, 0x00, 0x03, 0xE8]) +
    ag(0x251, [0x03, 0xE8, 0x00, 0x10, 0x00, 0x01, 0x00, 0x00], step=0x35) +
    bytes([10, 0x00, 0x08, 10, 0x00, 0x00, 10, 0x00, 0x00]))
put("agilex_decode", "estop_and_fault", b"\x00" +
    ag(0x211, [0x01, 0x01, 0x00, 0xF0, 0x00, 0x00, 0x00, 0x02]) +
    ag(0x211, [0x02, 0x01, 0x00, 0xF0, 0x01, 0x09, 0x00, 0x03], step=0xC1) +
    ag(0x211, [0x00, 0x03, 0x00, 0xF0, 0x00, 0x00, 0x00, 0x04]))
put("agilex_decode", "bad_dlc_and_enum", b"\x01" +
    ag(0x211, [0x07, 0x09, 0, 0, 0, 0, 0, 0]) + ag(0x221, [1, 2, 3], dlc=3) +
    ag(0x311, [0xFF] * 8, dlc=15) + ag(0x151, [0] * 8))
put("agilex_decode", "v1_detect", b"\x00" + ag(0x151, [0] * 8) + normal)

# CANopen: [mode] then per step [op][extra][sel][flags][8 data] (op % 4: 0 Read,
# 1 Write (+2 bytes), 2 WriteLatest (+2 bytes), 3 none); sel indexes fuzz_canopen Ids().
CO = {"nmt": 0, "sync": 1, "emcy1": 2, "sdo1": 4, "sdo2": 5, "rsdo1": 8, "hb1": 10, "hb2": 11,
      "tpdo1": 12, "tpdo2": 13, "rpdo1": 14}
def co(op, sel, data, extra=b"", dlc=8):
    return bytes([op]) + extra + frame(CO[sel], dlc, data)

put("canopen_decode", "heartbeats", b"\x00" + co(0x13, "hb1", [0x00], dlc=1) +
    co(0x13, "hb2", [0x7F], dlc=1) + co(0x13, "hb1", [0x05], dlc=1))
put("canopen_decode", "sdo_read_reply", b"\x00" + co(0x10, "sdo1", [0x4B, 0x41, 0x60, 0, 0x37, 0x02, 0, 0]) +
    co(0x10, "sdo1", [0x43, 0x00, 0x60, 0x00, 0x00, 0x00, 0x00, 0x00]))
put("canopen_decode", "sdo_write_ack_abort", b"\x01" +
    co(0x11, "sdo1", [0x60, 0x40, 0x60, 0, 0, 0, 0, 0], extra=b"\x0f\x02") +
    co(0x11, "sdo1", [0x80, 0x40, 0x60, 0, 0x00, 0x00, 0x02, 0x06], extra=b"\x06\x02") +
    co(0xF3, "sdo1", [0x60, 0x40, 0x60, 0, 0, 0, 0, 0]))
put("canopen_decode", "emcy_tpdo", b"\x08" + co(0x13, "emcy1", [0x10, 0x81, 0x11, 0, 0, 0, 0, 0]) +
    co(0x13, "emcy1", [0, 0, 0, 0, 0, 0, 0, 0]) +
    co(0x13, "tpdo1", [0xE8, 0x03, 0, 0, 0x18, 0xFC, 0xFF, 0xFF]) +
    co(0x13, "tpdo2", [0x10, 0, 0, 0, 0x10, 0, 0, 0]))
put("canopen_decode", "nmt_sync_requests", b"\x04" + co(0x03, "nmt", [0x01, 0x00], dlc=2) +
    co(0x03, "sync", [], dlc=0) + co(0x02, "rsdo1", [0x2B, 0x40, 0x60, 0, 0x0F, 0, 0, 0], extra=b"\x10\x00") +
    co(0x03, "rpdo1", [0x64, 0, 0, 0, 0x9C, 0xFF, 0xFF, 0xFF]))
put("canopen_decode", "timeouts", b"\x03" + bytes([0xF0, 0xE0, 0xF0, 0xD0, 0xF3, 0xF3]) + bytes(20))

# ---------------------------------------------------------------- C API ingest ---------
# Ops (op % 6): 0 pose, 1 depth, 2 LiDAR, 3 RGB, 4 detections, 5 outputs.
def pose(stamp=3, pos=0, ori=0):
    return bytes([0, 0, stamp, pos, ori])

def depth(w, h, enc=0, fill=1, payload=b"", stride=0):
    # struct_size ok, forward stamp, sides, encoding, tight stride, default intrinsics,
    # body pose (no camera pose), fill byte, then pixel bytes.
    return bytes([1, 0, 3, w - 1, h - 1, enc, stride, 0, 0, fill, len(payload)]) + payload

def lidar(points, frame=0, stride=0):
    b = bytes([2, 0, 3, frame, len(points), stride])
    for p in points:
        b += bytes(int(round(c / 0.05 + 115)) & 0xFF for c in p)
    return b

def rgb(w, h, enc=0, fill=7, stride=0):
    return bytes([3, 0, 3, w - 1, h - 1, enc, stride, 0, fill])

def dets(n, label=0, conf=200, box=(4, 4, 8, 8), mask=False):
    b = bytes([4, 3, n, 0])
    for _ in range(n):
        b += bytes([label, 0, conf, 0 if not mask else 1, box[0], box[1], box[2], box[3]])
        if mask:
            b += b"\x05"
    return b

def out(k):
    return bytes([5, k])

walls = [(1.0 + 0.05 * i, -0.5 + 0.05 * j, 0.5) for i in range(2) for j in range(12)]
put("capi_ingest", "pose_depth_frontiers", pose() + depth(16, 12, payload=bytes(range(40))) +
    pose(3, 1, 1) + out(0) + out(1))
put("capi_ingest", "pose_lidar", pose() + lidar(walls) + out(0) + out(6))
put("capi_ingest", "rgb_detections_goal", pose() + depth(16, 12) + rgb(16, 12) + out(2 | (0 << 3)) +
    dets(2, mask=True) + out(3) + out(6))
put("capi_ingest", "decision_loop", pose() + depth(32, 24, enc=0, fill=1) + out(2) + out(3 | 0x40) +
    out(4) + out(6) + out(7) + pose(3, 2, 2) + out(5) + out(3 | 0x40))
put("capi_ingest", "uint16_depth", pose() + depth(8, 6, enc=1, payload=bytes([0xE8, 0x03, 0xD0, 0x07])))
put("capi_ingest", "backwards_stamps", pose() + bytes([0, 0, 1, 0, 0]) + bytes([1, 0, 1, 3, 3, 0, 0, 0, 0, 1, 0]) +
    bytes([3, 0, 1, 3, 3, 0, 0, 0, 1]) + bytes([0, 0, 0, 0, 0]))
put("capi_ingest", "hostile_values", bytes([0, 0, 2, 0x00, 255, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1]) +
    bytes([1, 0, 3, 210, 4, 7, 255, 250, 1, 2, 3, 4, 0, 0, 0]) +
    bytes([3, 0, 3, 205, 208, 255, 235, 200, 2, 0]) + bytes([4, 3, 250, 0]) +
    bytes([4, 3, 1, 235, 0, 0, 230, 1]))
# Strides far beyond the buffer, with data_size set to the true size (stride bytes 250..252
# pick 2^40, SIZE_MAX - 3 and 4096 rows in turn; LiDAR 254: 2^40 floats): each is refused.
put("capi_ingest", "hostile_strides", pose() + depth(16, 12, stride=250) + depth(16, 12, stride=251) +
    depth(16, 12, stride=252) + rgb(16, 12, stride=250) + rgb(16, 12, stride=251) +
    lidar(walls[:4], stride=254) + out(0))
put("capi_ingest", "panorama", pose() + bytes([3, 0, 3, 15, 7, 0x60, 0, 0, 9]) + out(2) + out(3))

# ---------------------------------------------------------------- config text ----------
# [mode] + YAML: mode & 3 != 3 creates a navigator, & 4 drives it, & 8 also parses the text
# as a base configuration.
for n in sorted(os.listdir(os.path.join(ROOT, "configs"))):
    p = os.path.join(ROOT, "configs", n)
    if n.endswith(".yaml"):
        put("capi_config", "nav_" + n, b"\x04" + open(p, "rb").read())
for n in sorted(os.listdir(os.path.join(ROOT, "configs", "platform"))):
    put("capi_config", "base_" + n, b"\x0b" + open(os.path.join(ROOT, "configs", "platform", n), "rb").read())
put("capi_config", "empty", b"\x04")
# Struct base config (mode bit 4): protocol/transport byte, field mask, values, then ops.
put("capi_config", "base_struct_sim", b"\x13" + bytes([0x00, 0x00]) + bytes([1, 3, 1, 0x33, 0x35, 1, 1]))
put("capi_config", "base_struct_cia402", b"\x13" + bytes([0x01, 0x03, 0, 10, 0, 0x40, 1, 0, 20]) +
    bytes([1, 12, 0x20, 0x12, 0x23, 0x0C, 0x52, 1]))
put("capi_config", "base_struct_hostile", b"\x13" + bytes([0x80, 1, 2, 3, 0xFF, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 7]))
# Strict YAML: duplicate keys, a second document, quoted numbers, YAML 1.1 booleans,
# unknown names inside category maps, and file contents that must not be echoed.
put("capi_config", "duplicate_keys", b"\x00map: {resolution: 0.1, resolution: 0.2}\n")
put("capi_config", "multi_document", b"\x00map: {resolution: 0.1}\n---\nmap: {resolution: 0.2}\n")
put("capi_config", "quoted_number", b"\x00frontier: {max_count: '8'}\nmap: {resolution: \"0.1\"}\n")
put("capi_config", "yaml11_booleans", b"\x00depth: {near_field: yes}\nplanner: {unknown_traversable: True}\n")
put("capi_config", "unknown_category", b"\x00target:\n  category_max_shift: {zebra: 1}\n  aliases: {zebra: [horse]}\n")
put("capi_config", "shadow_like", b"\x20root:$6$salt$hash:19000:0:99999:7:::\ndaemon:*:19000:0:99999:7:::\n")
# Through a file (mode 32), and a file grown past the 1 MiB limit (mode 64).
put("capi_config", "file_load", b"\x24map:\n  resolution: 0.1\nfrontier:\n  max_count: 8\n")
put("capi_config", "file_oversized", b"\x64map: {resolution: 0.1}\n")
put("capi_config", "unknown_key", b"\x00map:\n  resolution: 0.05\n  bogus: 1\n")
put("capi_config", "wrong_type", b"\x00map: {resolution: [1, 2]}\ndepth: {min_range: abc}\n")
put("capi_config", "out_of_range", b"\x00map: {resolution: -1.0, local_window: 0}\n"
    b"depth: {min_range: 5.0, max_range: 0.1}\nfrontier: {max_count: 100000}\n")
put("capi_config", "not_a_map", b"\x08- 1\n- 2\n")
put("capi_config", "bad_yaml", b"\x08map: {resolution: 0.05\n  ]]: &a *b\n")
put("capi_config", "nan_inf", b"\x04map: {resolution: .nan}\ndepth: {max_range: .inf}\n")
put("capi_config", "anchors", b"\x0ca: &x {resolution: 0.05}\nmap: *x\nbase: {protocol: cia402, transport: sim}\n")

# ---------------------------------------------------------------- vlm_response ---------
# Byte 0: label style (0 <id_k>, 1 letters, 2 numbers); byte 1: active candidates - 1; then
# the HTTP body of a chat-completions answer.
def answer(content, **choice):
    ch = {"index": 0, "message": {"role": "assistant", "content": content},
          "finish_reason": "stop"}
    ch.update(choice)
    return json.dumps({"choices": [ch]})


def vlm(style, n, body):
    return bytes([style, n - 1]) + body.encode()


def tok(t, lp, top=()):
    return {"token": t, "logprob": lp, "top_logprobs": [{"token": a, "logprob": v} for a, v in top]}


put("vlm_response", "id_token_answer", vlm(0, 3, answer("<id_1>")))
put("vlm_response", "letter_logprobs", vlm(1, 3, answer("B", logprobs={"content": [
    tok("B", -0.2, [("B", -0.2), ("A", -1.9), ("C", -3.0)])]})))
put("vlm_response", "id_token_split_logprobs", vlm(0, 12, answer("<id_10>", logprobs={"content": [
    tok("<", 0), tok("id", 0), tok("_", 0), tok("1", -0.1, [("1", -0.1), ("2", -2.5)]),
    tok("0", -0.3, [("0", -0.3), ("1", -1.4)]), tok(">", 0)]})))
put("vlm_response", "json_schema_answer", vlm(1, 4, answer('{"candidate": "D"}')))
put("vlm_response", "error_body", vlm(0, 2, json.dumps(
    {"error": {"message": "model not loaded", "type": "server_error"}})))
put("vlm_response", "refusal", vlm(2, 5, json.dumps({"choices": [{"index": 0, "message": {
    "role": "assistant", "content": None, "refusal": "no"}, "finish_reason": "stop"}]})))
put("vlm_response", "truncated", vlm(0, 3, answer("<id_1>")[:40]))

# ---------------------------------------------------------------- reference_replay -----
def replay(frame_key, episodes):
    d = {"episodes": episodes}
    if frame_key:
        d["frame"] = "intentnav_z_up"
    return json.dumps(d)

def step(action, pos, rot):
    return {"action": action, "agent_state": {"position": pos, "rotation": rot}}

sdk_ep = {"episode_id": "0", "scene_id": "house_0", "object_category": "chair",
          "reference_replay": [step("STOP", [1.0, 2.0, 0.0], [1.0, 0.0, 0.0, 0.0]),
                               step("MOVE_FORWARD", [1.25, 2.0, 0.0], [1.0, 0.0, 0.0, 0.0]),
                               step("TURN_LEFT", [1.25, 2.0, 0.0],
                                    [math.cos(math.pi / 12), 0, 0, math.sin(math.pi / 12)]),
                               step("STOP", [1.25, 2.0, 0.0], [1.0, 0.0, 0.0, 0.0])]}
put("reference_replay", "sdk_frame.json", replay(True, [sdk_ep]))
hab_ep = {"episode_id": "17", "scene_id": "mp3d/x/x.glb", "object_category": "bed",
          "reference_replay": [
              {"action": "STOP", "agent_state": {"position": [1.0, 0.1, -2.0],
                                                 "rotation": [0.0, 0.0, 0.0, 1.0]},
               "sensor_data": {"rgb": {"position": [0, 1.25, 0]}}},
              step("move_forward", [1.0, 0.1, -2.25], [0.0, 0.0, 0.0, 1.0]),
              step("LOOK_UP", [1.0, 0.1, -2.25], [0.0, 0.2588, 0.0, 0.9659]),
              step("turn_right", [1.0, 0.1, -2.25], [0.0, -0.2588, 0.0, 0.9659]),
              step("STOP", [1.0, 0.1, -2.25], [0.0, 0.0, 0.0, 1.0])]}
put("reference_replay", "habitat_web.json", replay(False, [hab_ep]))
put("reference_replay", "two_episodes.json", replay(True, [sdk_ep, dict(sdk_ep, episode_id="1")]))
put("reference_replay", "empty_steps.json", replay(True, [dict(sdk_ep, reference_replay=[])]))
put("reference_replay", "bad_action.json", replay(True, [dict(sdk_ep, reference_replay=[step("FLY", [0, 0, 0], [1, 0, 0, 0])])]))
put("reference_replay", "short_vectors.json", replay(False, [dict(hab_ep, reference_replay=[step("STOP", [1.0], [0.0])])]))
put("reference_replay", "wrong_types.json", '{"episodes": [{"episode_id": 3, "scene_id": null}]}')
put("reference_replay", "huge_numbers.json", replay(True, [dict(sdk_ep, reference_replay=[
    step("STOP", [1e308, -1e308, 0], [1e-320, 0, 0, 5e300])])]).replace("1e+308", "1e400"))
put("reference_replay", "not_json", "{\"episodes\": [")
put("reference_replay", "episodes_not_array.json", '{"frame": "intentnav_z_up", "episodes": {"a": 1}}')

# ---------------------------------------------------------------- DDS -------------------
class Cdr:
    """XCDR1 little endian with the encapsulation header."""
    def __init__(self):
        self.b = bytearray(b"\x00\x01\x00\x00")
    def align(self, n):
        while (len(self.b) - 4) % n:
            self.b.append(0)
    def i32(self, v):
        self.align(4); self.b += struct.pack("<i", v); return self
    def u32(self, v):
        self.align(4); self.b += struct.pack("<I", v); return self
    def i64(self, v):
        self.align(8); self.b += struct.pack("<q", v); return self
    def f64(self, v):
        self.align(8); self.b += struct.pack("<d", v); return self
    def bool(self, v):
        self.b.append(1 if v else 0); return self
    def str(self, s):
        s = s.encode(); self.u32(len(s) + 1); self.b += s + b"\x00"; return self
    def seq(self, data):
        self.u32(len(data)); self.b += bytes(data); return self

def odom_cdr(sec=5, nsec=0, q=(0, 0, 0, 1), nan=False):
    c = Cdr().i32(sec).u32(nsec).str("map").str("sensor")
    for v in (1.0, 2.0, 0.0) + tuple(q):
        c.f64(float("nan") if nan else v)
    for _ in range(36):
        c.f64(0.0)
    for v in (0.5, 0.0, 0.0, 0.0, 0.0, 0.1):
        c.f64(v)
    for _ in range(36):
        c.f64(0.0)
    return bytes(c.b)

def request_cdr(api, param, rid=2, noreply=False):
    c = Cdr().i64(rid).i64(api).i64(0).i32(0).bool(noreply).str(param).seq(b"")
    return bytes(c.b)

def response_cdr(rid, code, data):
    return bytes(Cdr().i64(rid).i64(1008).i32(code).str(data).seq(b"\x01\x02").b)

def raw(which, payload):
    # op 0x80 (raw CDR, rest of the input), topic selector.
    return bytes([0x80, which]) + payload

put("dds_decode", "odom_cdr", raw(0, odom_cdr()))
put("dds_decode", "odom_cdr_nan", raw(0, odom_cdr(nan=True)))
put("dds_decode", "odom_cdr_bad_quat", raw(0, odom_cdr(q=(0, 0, 0, 2))))
put("dds_decode", "odom_cdr_truncated", raw(0, odom_cdr()[:50]))
put("dds_decode", "go2_move_cdr", raw(1, request_cdr(1008, '{"x":0.5,"y":0.0,"z":0.2}')))
put("dds_decode", "go2_bad_json_cdr", raw(1, request_cdr(1008, '{"x":')))
put("dds_decode", "g1_velocity_cdr", raw(2, request_cdr(7105, '{"velocity":[0.3,0,0.1],"duration":1.0}')))
put("dds_decode", "g1_fsm_cdr", raw(2, request_cdr(7101, '{"data":4}')))
put("dds_decode", "response_cdr", raw(3, response_cdr(2, 3204, "bad parameter")))
# Struct path: op 1 odometry, 3 request (go2), 0x13 request (g1), 5 response, 6 conversions.
put("dds_decode", "struct_ops", bytes([1, 10, 0, 0, 0, 0, 0, 3, ord("m"), ord("a"), ord("p"), 0,
                                       10, 0x10, 0, 10, 0, 0, 5, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]) +
    bytes([3, 0, 0, 6, 0, 200, 3, ord("x"), 0, 0, 0, 0]) + bytes([5, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 4]) +
    bytes([6, 10, 0, 0x10, 0, 0, 0, 0, 0, 0, 0, 5, ord("/"), ord("a"), ord("_"), ord("b"), 0, 0, 0, 0, 0]))
