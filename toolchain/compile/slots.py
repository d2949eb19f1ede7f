"""An estimate of the D3D9 instruction slots a stage takes, from its SPIR-V.

fxc's count is not available here, so lantern estimates it from the SPIR-V
glslang writes for the stage, with these counting rules:

* every function call is inlined (fxc inlines everything): a call costs its
  callee;
* every block counts, both sides of a branch included (ps_2_0 flattens
  branches, and a static count holds both sides anyway);
* a loop whose trip count the SPIR-V states (a counter set to a constant,
  compared with a constant, stepped by a constant: what ``for (int i = 0; i <
  4; i++)`` compiles to) counts its body that many times, as fxc unrolls it;
  any other loop counts once;
* arithmetic costs what the D3D9 instruction set needs for it: 1 for add, mul,
  mad, dot, min/max, abs, frac, comparisons and selects (cmp); a vector divide
  is one rcp per component and a mul; a matrix product one dp4/mad per result
  component; the GLSL.std.450 functions their usual macro expansions (pow 3,
  normalize 3, length 2, sin/cos 8, atan2 22, ...);
* a texture sample is 1 texture slot;
* loads, stores, access chains, swizzles, constructors and integer loop
  bookkeeping are free (registers, swizzles and write masks in D3D9);
* what depends on parameters and constants alone is free: fxc moves it into
  the effect's preshader, which the CPU evaluates (``sin(uTime)``);
* a D3D9 instruction that is scalar only (rcp, rsq, exp, log, sincos) costs
  once per component of a vector result (``sin(uv * 90)`` of a float2 is two
  sincos);
* a value computed twice counts once, as fxc's optimiser shares it: the same
  operation on the same operands (a variable loaded twice without a store
  between is one value), the same call with the same arguments, and ``sin``
  and ``cos`` of one angle (one ``sincos``).

The rules leave out fxc's optimiser (common subexpressions, folded
constants, sincos sharing beyond one angle) and its own expansions, so the
estimate carries an error band, ``BAND``: fxc's count is taken to be at least
``estimate / (1 + BAND)``.  A stage whose lower bound is over its profile's
limit breaks the rule (FX8006): an error when every loop's trip count was
known, a warning when one was not.  An estimate over the limit but within the
band is recorded in the manifest (``slots``), not reported.  ``BAND`` is
calibrated on the dev pool of real effects (every one of which fxc compiled
for its profile): the largest estimate there is 1.38 times its limit
(prime31/Nez ``Doom.fx``, ps_2_0, six different sin/cos angles), so 0.4.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from toolchain.compile.spirv import _instructions, _words

BAND = 0.4  # how far the estimate may overcount fxc (calibrated: see the module comment)

_ARITH_1 = {
    126, 127, 129, 131, 133, 141, 140, 142, 143, 148,  # negate, add, sub, mul, mod, scale, dot
    164, 165, 166, 167, 168, 169,  # logical and select
    180, 181, 182, 183, 184, 185, 186, 187, 188, 189, 190, 191,  # float comparisons
    207, 208,  # OpDPdx, OpDPdy
    209,  # OpFwidth
}  # fmt: skip
_CONVERT_TO_INT = {109, 110}  # frc + sub in D3D9
_SCALAR_STD450 = {
    13,
    14,
    15,
    16,
    17,
    18,
    25,
    26,
    27,
    28,
    29,
    30,
    31,
    32,
}  # trig, pow, exp, log, sqrt
_CONSTANTS = {41, 42, 43, 44, 46}  # OpConstantTrue/False, OpConstant, Composite, Null
OP_VARIABLE, OP_ACCESS_CHAIN = 59, 65
STORAGE_UNIFORM = 2
_SAMPLES = set(range(87, 98))  # OpImageSample* and OpImageFetch-like lookups
# GLSL.std.450 instruction -> D3D9 slots (macro expansions)
_STD450 = {
    1: 3, 2: 3, 3: 2, 4: 1, 5: 3, 6: 3, 8: 2, 9: 2, 10: 1, 11: 1, 12: 1, 13: 8, 14: 8,
    15: 22, 16: 12, 17: 12, 18: 22, 19: 25, 20: 25, 21: 25, 22: 25, 23: 25, 24: 25,
    25: 22, 26: 3, 27: 2, 28: 2, 29: 1, 30: 1, 31: 2, 32: 1, 33: 60, 34: 60, 35: 2, 37: 1,
    38: 1, 39: 1, 40: 1, 41: 1, 42: 1, 43: 2, 44: 2, 45: 2, 46: 2, 48: 2, 49: 5, 50: 1,
    66: 2, 67: 3, 68: 2, 69: 3, 70: 4, 71: 3, 72: 8,
}  # fmt: skip
OP_EXT_INST = 12
OP_FUNCTION, OP_FUNCTION_END, OP_FUNCTION_CALL = 54, 56, 57
OP_LABEL, OP_LOOP_MERGE, OP_PHI = 248, 246, 245
OP_CONSTANT, OP_LOAD, OP_STORE = 43, 61, 62
OP_IADD, OP_ISUB, OP_FDIV = 128, 130, 136
OP_VECTOR_TIMES_MATRIX, OP_MATRIX_TIMES_VECTOR, OP_MATRIX_TIMES_MATRIX = 144, 145, 146
_LESS = {177: 0, 179: 1, 176: 0, 178: 1}  # SLessThan, SLessThanEqual, ULessThan, ULessThanEqual
_TYPE_VECTOR, _TYPE_MATRIX = 23, 24


def limits(profile_slots: tuple[int, int] | int) -> tuple[int, int | None]:
    """(arithmetic or total limit, texture limit or None when the two share)."""
    if isinstance(profile_slots, tuple):
        return profile_slots
    return profile_slots, None


@dataclass
class Estimate:
    arithmetic: int = 0
    texture: int = 0
    certain: bool = True  # every loop's trip count was known

    @property
    def total(self) -> int:
        return self.arithmetic + self.texture

    def over(self, profile_slots: tuple[int, int] | int) -> list[tuple[str, int, int]]:
        """(what, estimate, limit) for each count whose lower bound is over its limit."""
        arith, tex = limits(profile_slots)
        counts = [("arithmetic", self.arithmetic, arith), ("texture", self.texture, tex)]
        if tex is None:
            counts = [("", self.total, arith)]
        return [(w, n, lim) for w, n, lim in counts if lim is not None and n / (1 + BAND) > lim]

    def to_json(self, profile_slots: tuple[int, int] | int) -> dict[str, object]:
        arith, tex = limits(profile_slots)
        return {
            "arithmetic": self.arithmetic,
            "texture": self.texture,
            "limit": [arith, tex] if tex is not None else arith,
            "loops_known": self.certain,
        }


def estimate(data: bytes) -> Estimate:
    """The slots the entry point ``main`` of this SPIR-V module takes."""
    return _Counter(data).entry()


class _Counter:
    def __init__(self, data: bytes) -> None:
        self.w = _words(data)
        self.ins = _instructions(self.w)
        self.constants: dict[int, int] = {}
        self.components: dict[int, int] = {}  # type id -> components (vectors, matrix columns)
        self.columns: dict[int, int] = {}  # matrix type id -> columns
        self.functions: dict[int, tuple[int, int]] = {}  # id -> instruction range
        self.entry_id = -1
        self.memo: dict[int, Estimate] = {}
        self.seen: dict[tuple[int, ...], int] = {}  # value key -> first result id
        self.same: dict[int, int] = {}  # result id -> the id of the value it repeats
        self.generation: dict[int, int] = {}  # variable id -> stores so far
        self.stored: dict[int, int] = {}  # variable id -> the value last stored
        self.uniform: set[int] = set()  # ids whose value depends on parameters and constants only
        self.uniform_blocks: set[int] = set()  # the parameter block variables
        current = -1
        for k, (op, i, n) in enumerate(self.ins):
            w = self.w
            if op == 15:  # OpEntryPoint
                self.entry_id = w[i + 2]
            elif op == _TYPE_VECTOR:
                self.components[w[i + 1]] = w[i + 3]
            elif op == _TYPE_MATRIX:
                self.columns[w[i + 1]] = w[i + 3]
                self.components[w[i + 1]] = self.components.get(w[i + 2], 4)
            elif op == OP_CONSTANT and n == 4:
                self.constants[w[i + 2]] = w[i + 3] if w[i + 3] < 2**31 else w[i + 3] - 2**32
            if op in _CONSTANTS and n >= 3:
                self.uniform.add(w[i + 2])
            elif op == OP_VARIABLE and current < 0 and w[i + 3] == STORAGE_UNIFORM:
                self.uniform_blocks.add(w[i + 2])
            elif op == OP_FUNCTION:
                current = w[i + 2]
                self.functions[current] = (k, k)
            elif op == OP_FUNCTION_END and current >= 0:
                self.functions[current] = (self.functions[current][0], k)
                current = -1

    def entry(self) -> Estimate:
        return self.function(self.entry_id)

    def function(self, fid: int) -> Estimate:
        if fid in self.memo:
            return self.memo[fid]
        self.memo[fid] = Estimate()  # recursion (not in HLSL) costs nothing more
        start, end = self.functions.get(fid, (0, 0))
        result = self.range(start, end)
        self.memo[fid] = result
        return result

    def _value(self, op: int, i: int, n: int) -> tuple[int, bool]:
        """Value-number an instruction: (its result id, whether it repeats an earlier one)."""
        w = self.w
        if op == OP_STORE:
            pointer = self.same.get(w[i + 1], w[i + 1])
            self.generation[pointer] = self.generation.get(pointer, 0) + 1
            self.stored[w[i + 1]] = self.same.get(w[i + 2], w[i + 2])
            return -1, False
        if n < 3:
            return -1, False
        result = w[i + 2]
        operands = tuple(self.same.get(x, x) for x in w[i + 3 : i + n])
        if op == OP_FUNCTION_CALL:
            # Arguments are passed in temporaries: a call is known by the values in them.
            args = tuple(self.stored.get(a, -a) for a in w[i + 4 : i + n])
            key: tuple[int, ...] = (op, w[i + 3], *args)
            for a in w[i + 4 : i + n]:  # the callee may write them
                self.generation[a] = self.generation.get(a, 0) + 1
                self.stored.pop(a, None)
        elif op == OP_LOAD:
            pointer = self.same.get(w[i + 3], w[i + 3])
            key = (op, pointer, self.generation.get(pointer, 0))
        elif op == OP_EXT_INST and w[i + 4] in (13, 14):  # sin, cos: one sincos
            key = (op, 13, *operands[2:])
        else:
            key = (op, w[i + 1], *operands)
        first = self.seen.get(key)
        if first is None:
            self.seen[key] = result
            return result, False
        self.same[result] = first
        return result, True

    def range(self, start: int, end: int) -> Estimate:
        out = Estimate()
        k = start
        while k < end:
            op, i, n = self.ins[k]
            if op not in (OP_LOOP_MERGE, OP_LABEL) and self._value(op, i, n)[1]:
                k += 1
                continue
            if op == OP_LOOP_MERGE:
                merge = self.w[i + 1]
                stop = self._label_index(merge, k, end)
                body = self.range(k + 1, stop)
                trips = self._trip_count(k, stop)
                if trips is None:
                    out.certain = False
                    trips = 1
                out.arithmetic += body.arithmetic * trips
                out.texture += body.texture * trips
                out.certain &= body.certain
                k = stop
                continue
            if op == OP_FUNCTION_CALL:
                callee = self.function(self.w[i + 3])
                out.arithmetic += callee.arithmetic
                out.texture += callee.texture
                out.certain &= callee.certain
            elif op in _SAMPLES:
                out.texture += 1
            elif not self._preshader(op, i, n):
                out.arithmetic += self._cost(op, i)
            k += 1
        return out

    def _preshader(self, op: int, i: int, n: int) -> bool:
        """Whether the instruction's result depends on parameters and constants alone
        (and so costs the shader nothing); records it."""
        w = self.w
        if n < 3 or op in (OP_STORE, OP_FUNCTION_CALL) or op in _SAMPLES:
            return False
        result = w[i + 2]
        if op == OP_ACCESS_CHAIN:
            base = self.same.get(w[i + 3], w[i + 3])
            ok = base in self.uniform_blocks and all(
                self.same.get(x, x) in self.uniform for x in w[i + 4 : i + n]
            )
            if ok:
                self.uniform_blocks.add(result)
            return ok
        if op == OP_LOAD:
            ok = self.same.get(w[i + 3], w[i + 3]) in self.uniform_blocks
        elif op == OP_EXT_INST:
            ok = all(self.same.get(x, x) in self.uniform for x in w[i + 5 : i + n])
        else:
            ok = all(self.same.get(x, x) in self.uniform for x in w[i + 3 : i + n])
        if ok:
            self.uniform.add(result)
        return ok

    def _cost(self, op: int, i: int) -> int:
        w = self.w
        if op in _ARITH_1 or op in _CONVERT_TO_INT:
            return 2 if op in _CONVERT_TO_INT else 1
        if op == OP_FDIV:
            return 1 + self.components.get(w[i + 1], 1)  # rcp per component, then mul
        if op in (OP_VECTOR_TIMES_MATRIX, OP_MATRIX_TIMES_VECTOR):
            return self.components.get(w[i + 1], 1)
        if op == OP_MATRIX_TIMES_MATRIX:
            t = w[i + 1]
            return self.columns.get(t, 4) * self.components.get(t, 4)
        if op == OP_EXT_INST:
            cost = _STD450.get(w[i + 4], 1)
            if w[i + 4] in _SCALAR_STD450:
                cost *= self.components.get(w[i + 1], 1)
            return cost
        return 0

    def _label_index(self, label: int, after: int, end: int) -> int:
        for k in range(after, end):
            op, i, _ = self.ins[k]
            if op == OP_LABEL and self.w[i + 1] == label:
                return k
        return end

    def _trip_count(self, loop: int, stop: int) -> int | None:
        """The iterations of ``for (i = a; i < b; i += s)`` with constant a, b, s: the
        counter is an OpPhi (glslang legalises HLSL to SSA) or a variable."""
        w = self.w
        header = loop
        while header > 0 and self.ins[header][0] != OP_LABEL:
            header -= 1
        compare = None
        for k in range(header, min(stop, loop + 12)):
            op, i, _ = self.ins[k]
            if op in _LESS and w[i + 4] in self.constants:
                compare = (w[i + 3], self.constants[w[i + 4]] + _LESS[op])
                break
        if compare is None:
            return None
        counter, limit = compare
        made = {w[i + 2]: (op, i) for op, i, _ in self.ins[header:stop] if op in (OP_IADD, OP_ISUB)}
        init = step = None
        phi = next((i for op, i, n in self.ins[header:loop] if op == OP_PHI
                    and w[i + 2] == counter), None)  # fmt: skip
        if phi is not None:
            _, _, n = next(x for x in self.ins[header:loop] if x[1] == phi)
            values = [w[phi + 3 + 2 * j] for j in range((n - 3) // 2)]
            for v in values:
                if v in self.constants:
                    init = self.constants[v]
                elif v in made:
                    step = self._step(made[v], counter)
        else:
            var = next((w[i + 3] for op, i, _ in self.ins[header:stop] if op == OP_LOAD
                        and w[i + 2] == counter), None)  # fmt: skip
            if var is None:
                return None
            for op, i, _ in reversed(self.ins[:header]):
                if op == OP_STORE and w[i + 1] == var:
                    init = self.constants.get(w[i + 2])
                    break
            for op, i, _ in self.ins[loop:stop]:
                if op == OP_STORE and w[i + 1] == var and w[i + 2] in made:
                    step = self._step(made[w[i + 2]], None)
        if init is None or not step or step < 0:
            return None
        return max(0, math.ceil((limit - init) / step))

    def _step(self, made: tuple[int, int], counter: int | None) -> int | None:
        op, i = made
        w = self.w
        if w[i + 4] not in self.constants or (counter is not None and w[i + 3] != counter):
            return None
        s = self.constants[w[i + 4]]
        return s if op == OP_IADD else -s
