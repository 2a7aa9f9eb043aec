"""Processor-in-the-loop runner: the geoslew target image executed on an emulated Cortex-M.

The image (tools/target/, `make image`) is the flight library linked with a startup file,
a vector table and a mailbox dispatcher. `Target` loads its ELF with pyelftools into a
Unicorn engine whose CPU model is the target core (Cortex-M3: no FPU, so a stray FPU
instruction in the soft-float image faults; Cortex-M4: FPv4-SP, enabled by the image's
own reset handler through CPACR), runs the reset handler up to the dispatcher's stop
point, and then serves one call per mailbox command: write the command and its inputs,
resume, stop when the core is back at `gs_target_wait`, read status and outputs.

Layouts are taken from the image's DWARF (arm-none-eabi enums are one byte, so the host
cffi layouts do not apply), and so are the command numbers and the library's enum values.

Every call is measured: instructions executed (a block hook adding the instruction count
of each translated block, precomputed from the image's disassembly) and an estimated
cycle count under `CYCLE_MODEL` (see there). Optionally the stack high-water mark of a
call is measured by painting the free stack before it.
"""

from __future__ import annotations

import bisect
import re
import struct
import subprocess
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable, Sequence

import numpy as np

from pyharness.armregs import reglist_words

CORES = ("cortex-m3", "cortex-m4f")
REPO = Path(__file__).resolve().parent.parent
FLASH_BASE, FLASH_SIZE = 0x08000000, 256 * 1024
RAM_BASE, RAM_SIZE = 0x20000000, 64 * 1024
SCS_BASE, SCS_SIZE = 0xE000E000, 0x1000
CPACR = 0xE000ED88
PAINT = 0xA5
MAGIC = 0x47534C57  # GS_TGT_MAGIC, tools/target/mailbox.h

CYCLE_MODEL = (
    "Cycle estimate (an approximation of the Cortex-M3/M4 TRM timings, no wait states, no "
    "cache or flash accelerator effects): 1 cycle per ALU, move, compare, shift, IT, "
    "branch-not-taken and FPU arithmetic op (vadd/vsub/vmul/vneg/vabs/vcmp/vcvt/vmov/vmrs); "
    "2 per single load/store (ldr/str/vldr/vstr, tbb/tbh); 3 per ldrd/strd; 1+N for "
    "ldm/stm/push/pop/vpush/vpop/vldm/vstm of N words; +2 for every taken branch, call or "
    "return (any non-sequential block transition); fused/chained FPU multiply-accumulate "
    "(vmla/vmls/vfma/vfms/vfnma/vfnms) 3; vdiv/vsqrt 14; sdiv/udiv 7 (2-12); multiply 1, "
    "except Cortex-M3 mla/mls 2, umull/smull 4, umlal/smlal 5. The Cortex-M3 soft-float "
    "helpers (__aeabi_fadd etc., libgcc) are ordinary code: counted instruction by instruction."
)


class PilError(RuntimeError):
    """The image is missing, malformed, or the emulated core stopped somewhere unexpected."""


def image_path(core: str) -> Path:
    if core not in CORES:
        raise ValueError(f"core must be one of {CORES}, not {core!r}")
    return REPO / "build" / f"image-{core}" / "geoslew.elf"


def require_image(core: str) -> Path:
    p = image_path(core)
    if not p.exists():
        raise PilError(f"{p} is missing: run `make arm image` first")
    return p


# ---------------------------------------------------------------------------------------
# DWARF layouts


@dataclass
class CType:
    kind: str                     # "base", "struct", "array", "enum", "pointer"
    size: int
    fmt: str = ""                 # struct format char for base/enum/pointer
    members: dict[str, tuple[int, "CType"]] = field(default_factory=dict)
    elem: "CType | None" = None
    count: int = 0


_BASE_FMT = {(4, 4): "f", (4, 8): "d", (5, 1): "b", (5, 2): "h", (5, 4): "i", (5, 8): "q",
             (6, 1): "b", (7, 1): "B", (7, 2): "H", (7, 4): "I", (7, 8): "Q", (8, 1): "B",
             (2, 1): "B"}


class Dwarf:
    """Types of global variables and every enumerator, from the image's DWARF."""

    def __init__(self, elffile: Any) -> None:
        self.variables: dict[str, Any] = {}
        self.enumerators: dict[str, int] = {}
        self._cache: dict[int, CType] = {}
        dw = elffile.get_dwarf_info()
        for cu in dw.iter_CUs():
            for die in cu.iter_DIEs():
                if die.tag == "DW_TAG_variable" and "DW_AT_name" in die.attributes and "DW_AT_type" in die.attributes:
                    self.variables.setdefault(die.attributes["DW_AT_name"].value.decode(), die)
                elif die.tag == "DW_TAG_enumerator":
                    self.enumerators[die.attributes["DW_AT_name"].value.decode()] = int(
                        die.attributes["DW_AT_const_value"].value)

    def var_type(self, name: str) -> CType:
        if name not in self.variables:
            raise PilError(f"no DWARF for variable {name}")
        return self._type(self.variables[name].get_DIE_from_attribute("DW_AT_type"))

    def _type(self, die: Any) -> CType:
        key = die.offset
        if key in self._cache:
            return self._cache[key]
        tag = die.tag
        if tag in ("DW_TAG_typedef", "DW_TAG_const_type", "DW_TAG_volatile_type"):
            t = self._type(die.get_DIE_from_attribute("DW_AT_type"))
        elif tag == "DW_TAG_base_type":
            enc, size = die.attributes["DW_AT_encoding"].value, die.attributes["DW_AT_byte_size"].value
            t = CType("base", size, _BASE_FMT[(enc, size)])
        elif tag == "DW_TAG_enumeration_type":
            size = die.attributes["DW_AT_byte_size"].value
            signed = any(int(c.attributes["DW_AT_const_value"].value) < 0 for c in die.iter_children())
            t = CType("enum", size, {1: "b", 2: "h", 4: "i"}[size] if signed else {1: "B", 2: "H", 4: "I"}[size])
        elif tag == "DW_TAG_pointer_type":
            t = CType("pointer", 4, "I")
        elif tag in ("DW_TAG_structure_type", "DW_TAG_union_type"):
            t = CType("struct", die.attributes["DW_AT_byte_size"].value)
            self._cache[key] = t
            for m in die.iter_children():
                if m.tag != "DW_TAG_member":
                    continue
                off = m.attributes["DW_AT_data_member_location"].value if "DW_AT_data_member_location" in m.attributes else 0
                t.members[m.attributes["DW_AT_name"].value.decode()] = (int(off), self._type(m.get_DIE_from_attribute("DW_AT_type")))
        elif tag == "DW_TAG_array_type":
            elem = self._type(die.get_DIE_from_attribute("DW_AT_type"))
            count = 1
            for sub in die.iter_children():
                if sub.tag == "DW_TAG_subrange_type":
                    if "DW_AT_count" in sub.attributes:
                        count *= int(sub.attributes["DW_AT_count"].value)
                    else:
                        count *= int(sub.attributes["DW_AT_upper_bound"].value) + 1
            t = CType("array", elem.size * count, elem=elem, count=count)
        else:
            raise PilError(f"unsupported DWARF type {tag}")
        self._cache[key] = t
        return t


def _resolve(t: CType, path: str) -> tuple[int, CType]:
    off = 0
    for part in path.split(".") if path else []:
        if t.kind != "struct" or part not in t.members:
            raise PilError(f"no member {part!r} in path {path!r}")
        o, t = t.members[part]
        off += o
    return off, t


def _encode(t: CType, value: Any, enums: dict[str, int]) -> bytes:
    if t.kind == "array":
        vals = list(value)
        if len(vals) != t.count:
            raise ValueError(f"expected {t.count} values, got {len(vals)}")
        return b"".join(_encode(t.elem, v, enums) for v in vals)  # type: ignore[arg-type]
    if t.kind == "struct":
        buf = bytearray(t.size)
        for name, v in value.items():
            o, mt = t.members[name]
            enc = _encode(mt, v, enums)
            buf[o:o + len(enc)] = enc
        return bytes(buf)
    if isinstance(value, str):
        value = enums[value]
    if t.fmt in "fd":
        return struct.pack("<" + t.fmt, float(value))
    return struct.pack("<" + t.fmt, int(value))


def _decode(t: CType, raw: bytes) -> Any:
    if t.kind == "array":
        vals = [_decode(t.elem, raw[i * t.elem.size:(i + 1) * t.elem.size]) for i in range(t.count)]  # type: ignore[union-attr]
        return np.array(vals, dtype=np.float64) if t.elem.fmt in "fd" else vals  # type: ignore[union-attr]
    if t.kind == "struct":
        return {n: _decode(mt, raw[o:o + mt.size]) for n, (o, mt) in t.members.items()}
    v = struct.unpack("<" + t.fmt, raw[:t.size])[0]
    return float(v) if t.fmt in "fd" else int(v)


# ---------------------------------------------------------------------------------------
# instruction table and cycle weights

_COND = ("eq", "ne", "cs", "hs", "cc", "lo", "mi", "pl", "vs", "vc", "hi", "ls", "ge", "lt", "gt", "le", "al")


def _words(ops: str) -> int:
    """Words moved by a load/store-multiple; at least one (a list-less form moves one)."""
    return max(reglist_words(ops), 1)


def insn_cycles(mnem: str, ops: str, core: str) -> int:
    """Cycles of one instruction under CYCLE_MODEL, excluding the taken-branch penalty."""
    b = mnem.split(".")[0]
    m3 = core == "cortex-m3"
    if b.startswith("v"):
        if b.startswith(("vdiv", "vsqrt")):
            return 14
        if b.startswith(("vmla", "vmls", "vnmla", "vnmls", "vfma", "vfms", "vfnma", "vfnms")):
            return 3
        if b.startswith(("vpush", "vpop", "vldm", "vstm")):
            return 1 + _words(ops)
        if b.startswith(("vldr", "vstr")):
            return 2
        if b.startswith("vmov") and len(re.findall(r"\br\d+\b|\b(?:ip|lr|fp|sl|sb)\b", ops)) >= 2:
            return 2
        return 1
    if b.startswith(("ldm", "stm", "push", "pop")):
        return 1 + _words(ops)
    if b.startswith(("ldrd", "strd")):
        return 3
    if b.startswith(("ldr", "str", "tbb", "tbh")):
        return 2
    if b.startswith(("sdiv", "udiv")):
        return 7
    if b.startswith(("umull", "smull")):
        return 4 if m3 else 1
    if b.startswith(("umlal", "smlal")):
        return 5 if m3 else 1
    if b.startswith(("mla", "mls")):
        return 2 if m3 else 1
    return 1


class InsnTable:
    """Address -> cycles of every instruction in the image (from objdump), for the hook."""

    def __init__(self, elf: Path, core: str) -> None:
        out = subprocess.run(["arm-none-eabi-objdump", "-d", "--no-show-raw-insn", str(elf)],
                             check=True, capture_output=True, text=True).stdout
        rx = re.compile(r"^\s*([0-9a-f]+):\s+([a-z][\w.]*)\s*(.*)$")
        addrs, cyc = [], []
        self.mnemonic: dict[int, str] = {}
        for line in out.splitlines():
            m = rx.match(line)
            if not m or m.group(2).startswith("."):
                continue
            a = int(m.group(1), 16)
            addrs.append(a)
            cyc.append(insn_cycles(m.group(2), m.group(3), core))
            self.mnemonic[a] = m.group(2)
        order = np.argsort(addrs)
        self.addrs = [addrs[i] for i in order]
        self.cycles = [cyc[i] for i in order]
        self._blocks: dict[tuple[int, int], tuple[int, int]] = {}

    def block(self, address: int, size: int) -> tuple[int, int]:
        key = (address, size)
        hit = self._blocks.get(key)
        if hit is None:
            lo = bisect.bisect_left(self.addrs, address)
            hi = bisect.bisect_left(self.addrs, address + size)
            if lo == hi or self.addrs[lo] != address:
                raise PilError(f"block at {address:#x} is not on an instruction boundary of the image")
            hit = (hi - lo, sum(self.cycles[lo:hi]))
            self._blocks[key] = hit
        return hit


@dataclass
class CallStats:
    instructions: int
    cycles_est: int
    stack_bytes: int | None = None


# ---------------------------------------------------------------------------------------


class Target:
    """One emulated core running the geoslew image: reset once, then one call per command."""

    def __init__(self, core: str, elf: str | Path | None = None, measure_stack: bool = False) -> None:
        from elftools.elf.elffile import ELFFile
        from unicorn import UC_ARCH_ARM, UC_HOOK_BLOCK, UC_MODE_THUMB, Uc
        from unicorn import arm_const as ac

        self.core = core
        self.elf_path = Path(elf) if elf is not None else require_image(core)
        self.measure_stack = measure_stack
        self._ac = ac
        with open(self.elf_path, "rb") as fh:
            ef = ELFFile(fh)
            self.symbols = {s.name: s["st_value"] for s in ef.get_section_by_name(".symtab").iter_symbols() if s.name}
            segments = [(seg["p_paddr"], seg.data()) for seg in ef.iter_segments()
                        if seg["p_type"] == "PT_LOAD" and seg["p_filesz"] > 0]
            self.dwarf = Dwarf(ef)
        self.enums = self.dwarf.enumerators
        self.mailbox_type = self.dwarf.var_type("gs_mailbox")
        self.mailbox = self.symbols["gs_mailbox"]
        self.wait = self.symbols["gs_target_wait"] & ~1
        self.table = InsnTable(self.elf_path, core)

        # Not UC_MODE_MCLASS: Unicorn 2 (cpu_arm_init) replaces any model chosen with
        # Cortex-M33 when that mode flag is set. The Cortex-M3/M4 models are M-profile by
        # themselves (ARMv7-M, Thumb only); the M3 model rejects FPU instructions.
        uc = Uc(UC_ARCH_ARM, UC_MODE_THUMB)
        model = ac.UC_CPU_ARM_CORTEX_M3 if core == "cortex-m3" else ac.UC_CPU_ARM_CORTEX_M4
        uc.ctl_set_cpu_model(model)
        if uc.ctl_get_cpu_model() != model:
            raise PilError(f"Unicorn did not take CPU model {model} for {core}")
        uc.mem_map(FLASH_BASE, FLASH_SIZE)
        uc.mem_map(RAM_BASE, RAM_SIZE)
        # Unicorn does not model the System Control Space: back it with plain memory so the
        # reset handler's CPACR write lands somewhere the harness can check it. (Unicorn's
        # Cortex-M4 model executes FPv4-SP instructions without consulting CPACR.)
        uc.mem_map(SCS_BASE, SCS_SIZE)
        for addr, data in segments:
            uc.mem_write(addr, data)
        self.uc = uc
        self._insns = 0
        self._cycles = 0
        self._next = -1
        uc.hook_add(UC_HOOK_BLOCK, self._on_block)
        self.sstack = self.symbols["_sstack"]
        # reset: run the image's own reset handler (SP, .data, .bss, CPACR) into main's loop
        self._run(self.symbols["Reset_Handler"] | 1)
        magic = struct.unpack("<I", uc.mem_read(self.mailbox, 4))[0]
        if magic != MAGIC:
            raise PilError(f"mailbox magic {magic:#x}: startup did not reach main")
        self.cpacr = struct.unpack("<I", uc.mem_read(CPACR, 4))[0]
        if core == "cortex-m4f" and (self.cpacr >> 20) & 0xF != 0xF:
            raise PilError(f"CPACR = {self.cpacr:#x}: the image did not enable cp10/cp11")
        self.last = CallStats(0, 0)

    # -- emulation -----------------------------------------------------------------------
    def _on_block(self, uc: Any, address: int, size: int, user: Any) -> None:
        n, c = self.table.block(address, size)
        self._insns += n
        self._cycles += c if address == self._next else c + 2
        self._next = address + size

    # Runaway guard per mailbox call: 1e9 instructions (33 s at 30 MHz). The heaviest real
    # call, a sail-family spin plan inside a Cortex-M3 flight step, is 2.6e8.
    def _run(self, begin: int, limit: int = 1_000_000_000) -> None:
        from unicorn import UcError

        try:
            self.uc.emu_start(begin, self.wait, count=limit)
        except UcError as exc:
            pc = self.uc.reg_read(self._ac.UC_ARM_REG_PC)
            raise PilError(f"{self.core}: emulation stopped at pc={pc:#x}: {exc}") from None
        pc = self.uc.reg_read(self._ac.UC_ARM_REG_PC)
        if pc != self.wait:
            raise PilError(f"{self.core}: core stopped at pc={pc:#x}, not at gs_target_wait "
                           f"(instruction limit {limit} or a fault; r0={self.uc.reg_read(self._ac.UC_ARM_REG_R0)})")

    def field(self, path: str) -> tuple[int, CType]:
        off, t = _resolve(self.mailbox_type, path)
        return self.mailbox + off, t

    def write(self, path: str, value: Any) -> None:
        addr, t = self.field(path)
        self.uc.mem_write(addr, _encode(t, value, self.enums))

    def read(self, path: str) -> Any:
        addr, t = self.field(path)
        return _decode(t, bytes(self.uc.mem_read(addr, t.size)))

    def call(self, cmd: str, inputs: dict[str, Any] | None = None) -> int:
        """Run command `cmd` (a GS_TGT_* name) with inputs {mailbox path: value}; returns the
        status; self.last holds the instruction and cycle counts of the call."""
        uc = self.uc
        u_addr, u_t = self.field("u")
        uc.mem_write(u_addr, bytes(u_t.size))
        for path, value in (inputs or {}).items():
            self.write(path, value)
        self.write("cmd", self.enums[cmd])
        self.write("status", -1000)
        sp = 0
        if self.measure_stack:
            sp = uc.reg_read(self._ac.UC_ARM_REG_SP)
            uc.mem_write(self.sstack, bytes([PAINT]) * (sp - self.sstack))
        self._insns = self._cycles = 0
        self._next = -1
        self._run((self.wait + 2) | 1)
        stack = None
        if self.measure_stack:
            buf = bytes(uc.mem_read(self.sstack, sp - self.sstack))
            untouched = len(buf) - len(buf.lstrip(bytes([PAINT])))
            stack = sp - (self.sstack + untouched)
        # the block transitions into and out of the command: do not count the resume itself
        self.last = CallStats(self._insns, self._cycles - 2, stack)
        return int(self.read("status"))

    def check(self, func: str, status: int) -> None:
        if status != 0:
            from pyharness.flight import FLOAT, GeoslewError

            if status == self.enums.get("GS_TGT_BAD_COMMAND", -100):
                raise PilError(f"{func}: command not known to the image")
            text = FLOAT.ffi.string(FLOAT.lib.gs_status_str(status)).decode()
            raise GeoslewError(f"{func} [{self.core}]", status, FLOAT.status_name(status), text)

    def run(self, func: str, cmd: str, inputs: dict[str, Any] | None = None) -> None:
        self.check(func, self.call(cmd, inputs))

    # -- kernels (the same arguments and results as pyharness.flight.Binding) -------------
    def natural_init(self, J1: float, Js: float, w0: Sequence[float], q_i: Sequence[float] = (1, 0, 0, 0)) -> None:
        self.run("gs_natural_init", "GS_TGT_NATURAL_INIT",
                 {"u.natural_init": {"J1": J1, "Js": Js, "w0": list(w0), "q_i": list(q_i)}})

    def spin_init(self, v: float, zeta: float, psi: float, beta: float, q_i: Sequence[float] = (1, 0, 0, 0)) -> None:
        self.run("gs_spin_init", "GS_TGT_SPIN_INIT",
                 {"u.spin_init": {"v": v, "zeta": zeta, "psi": psi, "beta": beta, "q_i": list(q_i)}})

    def _sample(self, func: str, cmd: str, t: float | None) -> tuple[np.ndarray, np.ndarray]:
        self.run(func, cmd, None if t is None else {"u.sample.t": t})
        return self.read("u.sample.q"), self.read("u.sample.w")

    def natural_eval(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        return self._sample("gs_natural_eval", "GS_TGT_NATURAL_EVAL", t)

    def asym_init(self, J: Sequence[float], w0: Sequence[float], q_i: Sequence[float] = (1, 0, 0, 0)) -> None:
        self.run("gs_asym_init", "GS_TGT_ASYM_INIT",
                 {"u.asym_init": {"J": list(J), "w0": list(w0), "q_i": list(q_i)}})

    def asym_eval(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        return self._sample("gs_asym_eval", "GS_TGT_ASYM_EVAL", t)

    def plan_asym(self, J: Sequence[float], q_i: Sequence[float], q_f: Sequence[float], T: float,
                  w_max: float) -> dict[str, Any]:
        """gs_plan_asym (no cone) on the target; the plan's fields."""
        self.run("gs_plan_asym", "GS_TGT_PLAN_ASYM", {"u.plan_asym.req": {
            "J": list(J), "q_i": list(q_i), "q_f": list(q_f), "T": T, "w_max": w_max,
            "cone": {"kind": 0}}})
        return self.read("u.plan_asym.out")

    def spin_eval(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        return self._sample("gs_spin_eval", "GS_TGT_SPIN_EVAL", t)

    def stepper_init(self, which: str, t0: float, dt: float) -> None:
        self.run("gs_coning_stepper_init", "GS_TGT_STEPPER_INIT",
                 {"u.stepper_init": {"which": 0 if which == "natural" else 1, "t0": t0, "dt": dt}})

    def stepper_next(self) -> tuple[np.ndarray, np.ndarray]:
        return self._sample("gs_coning_stepper_next", "GS_TGT_STEPPER_NEXT", None)

    def _cone(self, cone: Any) -> dict[str, Any]:
        if cone is None:
            return {"kind": 0}  # gs_cone_t.kind is an int32_t (gs_cone_kind_t values)
        return {"kind": 1 if cone.kind == "keep-out" else 2,
                "boresight_B": list(cone.boresight_B), "axis_R": list(cone.axis_R),
                "half_angle": float(cone.half_angle_rad)}

    def plan_natural(self, J1: float, Js: float, q_i: Sequence[float], q_f: Sequence[float], T: float,
                     w_max: float, cone: Any = None) -> dict[str, Any]:
        self.run("gs_plan_natural", "GS_TGT_PLAN_NATURAL", {"u.plan_natural.req": {
            "J1": J1, "Js": Js, "q_i": list(q_i), "q_f": list(q_f), "T": T, "w_max": w_max,
            "cone": self._cone(cone)}})
        o = self.read("u.plan_natural.out")
        return {"w0": o["w0"], "q_T": o["q_T"], "angle_error_rad": o["angle_error"], "energy_J": o["energy"],
                "cone_margin_rad": o["cone_margin"], "roots_found": o["roots_found"],
                "iterations": o["iterations"], "evaluations": o["evaluations"], "branch": o["branch"]}

    def plan_spin(self, J: Sequence[float], v: float | None, q_i: Sequence[float], T: float, w_max: float,
                  q_f: Sequence[float] | None = None, axis: Sequence[float] | None = None,
                  cone: Any = None) -> dict[str, Any]:
        if (q_f is None) == (axis is None):
            raise ValueError("give exactly one of q_f and axis")
        req: dict[str, Any] = {"J": list(J), "v": 0.0 if v is None else v, "v_free": 1 if v is None else 0,
                               "q_i": list(q_i), "T": T, "w_max": w_max, "cone": self._cone(cone)}
        if axis is not None:
            req.update(target=1, axis_R=list(axis), q_f=[1.0, 0.0, 0.0, 0.0])  # GS_TARGET_AXIS
        else:
            req.update(target=0, q_f=list(q_f))  # type: ignore[arg-type]  # GS_TARGET_ATTITUDE
        self.run("gs_plan_spin", "GS_TGT_PLAN_SPIN", {"u.plan_spin.req": req})
        o = self.read("u.plan_spin.out")
        return {"v": o["v"], "zeta": o["zeta"], "psi": o["psi"], "beta": o["beta"], "q_T": o["q_T"],
                "angle_error_rad": o["angle_error"], "F2": o["F2"], "cone_margin_rad": o["cone_margin"],
                "roots_found": o["roots_found"], "iterations": o["iterations"],
                "evaluations": o["evaluations"], "branch": o["branch"]}


    # -- resumable planner (gs_planner_*; the image's own gs_planner_t) -----------------------
    def planner_begin_natural(self, J1: float, Js: float, q_i: Sequence[float], q_f: Sequence[float], T: float,
                              w_max: float, cone: Any = None) -> int:
        """gs_planner_begin_natural; returns the status (no exception)."""
        return self.call("GS_TGT_PLANNER_BEGIN_NATURAL", {"u.plan_natural.req": {
            "J1": J1, "Js": Js, "q_i": list(q_i), "q_f": list(q_f), "T": T, "w_max": w_max,
            "cone": self._cone(cone)}})

    def planner_begin_spin(self, J: Sequence[float], v: float | None, q_i: Sequence[float], T: float, w_max: float,
                           q_f: Sequence[float] | None = None, axis: Sequence[float] | None = None,
                           cone: Any = None, cost: int = 0, w_start: Sequence[float] = (0.0, 0.0, 0.0),
                           w_end: Sequence[float] = (0.0, 0.0, 0.0)) -> int:
        """gs_planner_begin_spin; returns the status (no exception)."""
        req: dict[str, Any] = {"J": list(J), "v": 0.0 if v is None else v, "v_free": 1 if v is None else 0,
                               "q_i": list(q_i), "T": T, "w_max": w_max, "cone": self._cone(cone), "cost": cost,
                               "w_start": list(w_start), "w_end": list(w_end)}
        if axis is not None:
            req.update(target=1, axis_R=list(axis), q_f=[1.0, 0.0, 0.0, 0.0])  # GS_TARGET_AXIS
        else:
            req.update(target=0, q_f=list(q_f))  # type: ignore[arg-type]  # GS_TARGET_ATTITUDE
        return self.call("GS_TGT_PLANNER_BEGIN_SPIN", {"u.plan_spin.req": req})

    def planner_resume(self, budget: int) -> tuple[int, dict[str, Any]]:
        """One gs_planner_resume call: (status, progress); self.last has its CallStats."""
        st = self.call("GS_TGT_PLANNER_RESUME", {"u.planner_resume.budget": int(budget)})
        return st, self.read("u.planner_resume.progress")

    def planner_run(self, budget: int, max_calls: int = 10_000_000) -> dict[str, Any]:
        """Resume with `budget` until the plan is final: status, calls, total and worst-call
        instructions, work used, and the worst instructions per unit of one call."""
        calls = total = worst = 0
        per_unit = 0.0
        used = 0
        st, prog = 1, {}
        while st == 1 and calls < max_calls:
            st, prog = self.planner_resume(budget)
            calls += 1
            n = self.last.instructions
            total += n
            worst = max(worst, n)
            du = int(prog["work_used"]) - used
            used = int(prog["work_used"])
            if du > 0:
                per_unit = max(per_unit, n / du)
        return {"status": st, "calls": calls, "total_instructions": total, "worst_call_instructions": worst,
                "work_used": used, "work_cap": int(prog.get("work_cap", 0)), "worst_instructions_per_unit": per_unit}

    # -- tracking law and flight module ----------------------------------------------------
    def track_init(self, J: Sequence[float], k_w: float, k_q: float, u_max: float, du_max: float,
                   coast_off: float = 0.0, coast_on: float = 0.0) -> None:
        self.run("gs_track_init", "GS_TGT_TRACK_INIT", {"u.track_init": {
            "J": list(J), "k_w": k_w, "k_q": k_q, "u_max": u_max, "du_max": du_max,
            "coast_off": coast_off, "coast_on": coast_on}})

    def track_step(self, q: Sequence[float], w: Sequence[float], q_d: Sequence[float], w_d: Sequence[float],
                   dt: float, coast_allowed: bool = False) -> dict[str, Any]:
        self.run("gs_track_step", "GS_TGT_TRACK_STEP", {"u.track_step": {
            "q": list(q), "w": list(w), "q_d": list(q_d), "w_d": list(w_d), "dt": dt,
            "coast_allowed": int(bool(coast_allowed))}})
        return self.read("u.track_step.out")

    def se2_plan(self, X: float, Y: float, theta: float, T: float = 1.0,
                 obstacles: Sequence[Sequence[float]] = ()) -> dict[str, Any]:
        """gs_se2_plan (SE(2) robot, issue 15) on the image's planner instance."""
        obst = [{"x": float(o[0]), "y": float(o[1]), "r": float(o[2])} for o in obstacles]
        pad = [{"x": 0.0, "y": 0.0, "r": 0.0}] * (8 - len(obst))   # GS_SE2_OBST_MAX entries
        self.run("gs_se2_plan", "GS_TGT_SE2_PLAN", {"u.se2_plan.req": {
            "X": X, "Y": Y, "theta": theta, "T": T, "n_obst": len(obst), "obst": obst + pad}})
        addr, at = self.field("u.se2_plan.out.seg")   # an array of structs: decode the first
        s = _decode(at.elem, bytes(self.uc.mem_read(addr, at.elem.size)))  # type: ignore[union-attr]
        o = {k: self.read(f"u.se2_plan.out.{k}") for k in ("cost", "n_found", "n_seg", "collision_free", "end_err")}
        return {"H": s["H"], "M": s["M"], "c": s["c"], "branch": s["branch"], **o}


class PilFsw:
    """The flight module (gs_fsw_t) inside the emulated image, with the interface of
    pyharness.flight.Fsw: `command`, `step` -> (status, out), `reset`. `out` has the
    gs_fsw_out_t fields as attributes. Every step's CallStats is appended to `stats`."""

    def __init__(self, target: Target, **cfg: Any) -> None:
        from pyharness.flight import fsw_config

        self.t = target
        vals = fsw_config(**cfg)
        vals = {k: (list(v) if isinstance(v, (tuple, list, np.ndarray)) else v) for k, v in vals.items()}
        self.cfg = vals
        target.run("gs_fsw_init", "GS_TGT_FSW_INIT", {"u.fsw_init": vals})
        self._q_oi: list[float] = [1.0, 0.0, 0.0, 0.0]
        self._w_oi: list[float] = [0.0, 0.0, 0.0]
        self.stats: list[CallStats] = []
        self.out: Any = None

    def reset(self) -> None:
        self.t.run("gs_fsw_reset", "GS_TGT_FSW_RESET")

    def command(self, controller: str | int, q_f: Sequence[float], T: float, spin_v: float = 0.0,
                end: str = "rest", axis: Sequence[float] | None = None, plan_reserve: float | None = None,
                execution: str = "tau") -> None:
        from pyharness.flight import CONTROLLERS, EXECUTIONS, plan_reserve_for

        self.t.run("gs_fsw_command", "GS_TGT_FSW_COMMAND", {"u.fsw_command": {
            "controller": CONTROLLERS[controller] if isinstance(controller, str) else int(controller),
            "end": {"rest": 0, "spin": 1}[end], "q_f": [float(x) for x in q_f], "T": T, "spin_v": spin_v,
            "target": 0 if axis is None else 1,
            "axis": [1.0, 0.0, 0.0] if axis is None else [float(x) for x in axis],
            "plan_reserve": plan_reserve_for(controller, plan_reserve), "execution": EXECUTIONS[execution]}})

    def step(self, t_ms: int, q: Sequence[float], w: Sequence[float], h_w: Sequence[float] = (0.0, 0.0, 0.0),
             b_B: Sequence[float] = (0.0, 0.0, 0.0), q_oi: Sequence[float] | None = None,
             w_oi_I: Sequence[float] | None = None) -> tuple[int, Any]:
        from types import SimpleNamespace

        if q_oi is not None:
            self._q_oi = [float(x) for x in q_oi]
        if w_oi_I is not None:
            self._w_oi = [float(x) for x in w_oi_I]
        st = self.t.call("GS_TGT_FSW_STEP", {"u.fsw_step.in": {
            "t_ms": int(t_ms) & 0xFFFFFFFF, "q": [float(x) for x in q], "w": [float(x) for x in w],
            "h_w": [float(x) for x in h_w], "b_B": [float(x) for x in b_B], "q_oi": self._q_oi,
            "w_oi_I": self._w_oi}})
        if st == self.t.enums.get("GS_TGT_BAD_COMMAND", -100):
            raise PilError("gs_fsw_step: command not known to the image")
        self.stats.append(self.t.last)
        self.out = SimpleNamespace(**self.t.read("u.fsw_step.out"))
        return st, self.out


class PilBinding:
    """Stands in for pyharness.flight.FLOAT where the closed loop needs it
    (`closed_loop.run(..., binding=PilBinding("cortex-m4f"))`): `fsw(**cfg)` builds the
    flight module inside the emulated image. `last_fsw` keeps the instance (and its
    per-step CallStats)."""

    def __init__(self, core: str, target: Target | None = None) -> None:
        self.core = core
        self.target = target if target is not None else Target(core)
        self.last_fsw: PilFsw | None = None

    def fsw(self, **cfg: Any) -> PilFsw:
        self.last_fsw = PilFsw(self.target, **cfg)
        return self.last_fsw


TARGET_CHOICES = ("host",) + CORES


def binding_for(target: str) -> Any:
    """The flight-module binding for `geoslew simulate --target`: the host cffi float build
    for "host", else the emulated core's image (PilBinding)."""
    if target == "host":
        from pyharness.flight import FLOAT

        return FLOAT
    if target not in CORES:
        raise ValueError(f"target must be one of {TARGET_CHOICES}, not {target!r}")
    return PilBinding(target)


def count_with_code_hook(target: Target, cmd: str, inputs: dict[str, Any] | None = None) -> int:
    """Instructions of one call counted one by one (UC_HOOK_CODE): the slow reference the
    block-hook counter is tested against."""
    from unicorn import UC_HOOK_CODE

    n = [0]

    def hook(uc: Any, address: int, size: int, user: Any) -> None:
        n[0] += 1

    h = target.uc.hook_add(UC_HOOK_CODE, hook)
    target.uc.ctl_flush_tb()  # hooks instrument newly translated blocks only
    try:
        target.call(cmd, inputs)
    finally:
        target.uc.hook_del(h)
        target.uc.ctl_flush_tb()
    return n[0]


def image_sizes(core: str) -> dict[str, int]:
    """text/data/bss of the image (arm-none-eabi-size, Berkeley format); bss excludes the
    fixed 8 KiB stack region, reported separately as stack_region."""
    from elftools.elf.elffile import ELFFile

    elf = require_image(core)
    out = subprocess.run(["arm-none-eabi-size", str(elf)], check=True, capture_output=True, text=True).stdout
    text, data, bss = (int(x) for x in out.splitlines()[1].split()[:3])
    with open(elf, "rb") as fh:
        sec = ELFFile(fh).get_section_by_name(".stack")
        stack_region = sec["sh_size"] if sec is not None else 0
    return {"text": text, "data": data, "bss": bss - stack_region, "stack_region": stack_region,
            "flash": text + data}


def stack_report(core: str) -> dict[str, Any]:
    """The static worst-case stack analysis written by `make image` (tools/target/stack_usage.py)."""
    import json

    p = image_path(core).parent / "stack.json"
    if not p.exists():
        raise PilError(f"{p} is missing: run `make arm image` first")
    return json.loads(p.read_text())


def targets(cores: Iterable[str] = CORES, **kw: Any) -> dict[str, Target]:
    return {c: Target(c, **kw) for c in cores}

