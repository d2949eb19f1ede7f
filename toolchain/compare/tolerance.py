"""The tolerance model: how far a conformant GPU may be from the reference.

Per pixel and channel, a backend value ``u8`` passes when::

    |u8 - 255 * clamp(ref, 0, 1)| <= T
    T = min(cap, base + 255-scaled local contrast * 2**-subTexelPrecisionBits * k)

where the terms come from the specs:

* ``base`` (2 LSB): the UNORM8 conversion may round either way (±0.5 LSB by
  the Vulkan/GL rules for float → UNORM), plus float32 evaluation of the
  shader and of interpolated varyings against the float64 reference
  (observed ≤ 1.4 LSB on llvmpipe and lavapipe for the lamp suite).
* the texture term: bilinear weights are quantised to
  ``subTexelPrecisionBits`` (Vulkan's limit, ≥ 4; 8 on llvmpipe), so a
  filtered value can move by ``2**-bits`` of the contrast between the
  texels it blends.  The local contrast is measured on the reference image
  (max − min over the 3×3 neighbourhood) and ``k`` = 2 covers the shader's
  gain on the texel value.
* ``cap`` (4 LSB) bounds T, so high-contrast areas cannot hide a real error.

Post-processed frames (a chain of RGBA8 render textures, as bloom) add
``pass_lsb`` × the chain's gain to T and to the cap: every intermediate
target rounds to 8 bits, where two conformant GPUs may differ by one LSB,
and later passes amplify that (bloom: the bright pass's slope
1 / (1 − threshold) times the bloom intensity; the blur's weights sum to 1
and the screen blend's slope is at most 1).

Edges are judged differently: a pixel whose 3×3 neighbourhood in the
reference holds more than one primitive (or background) lies in the edge
band, where coverage depends on sub-pixel snapping.  There either
neighbouring reference value is admissible (within T of any reference value
in the neighbourhood, background included).  So that a half-pixel shift or a
flip cannot hide in that band, the coverage masks must also register:
intersection over union ≥ ``min_iou`` and centroid shift ≤
``max_centroid_shift`` pixels.  Both masks are read from pictures (the
pixels that differ from the clear colour), the reference's as the backend's:
a blended sprite whose alpha fades to zero covers its whole quad but shows
only its disc, and the primitive map would count the invisible rest.

Unstable pixels (automatic reference only): a shader with a discontinuity
(point sampling at a texel border, ``step``, a threshold, a ``clip`` edge)
changes its output abruptly under input changes as small as a GPU's own
error.  The stability run evaluates the effect again in float32 on the
geometry shifted by ±1/256 pixel in x, and in y (the sub-pixel grid vertices
snap to, so the varyings move by what snapping may move them; each axis
alone, since a pixel centre exactly on a texel border may round one way in x
and the other in y, as GL's bottom-up frame does); where one of those
references differs from the float64 one by more than ``unstable_lsb`` (half
an LSB: float32 rounding alone moves a stable pixel by hundredths), the pixel
is unstable and a backend value within T of any of them passes; in the edge
band, a pixel next to an unstable one may also take any value the stability
run's reference shows around it (a texel border meeting a silhouette).  The
count is reported (``unstable_pixels``); elsewhere nothing is loosened.

The LOD band (textures whose sampling depends on the LOD: a mip chain, or
different min and mag filters; engines/mips.py): GPUs compute the LOD their
own way within the spec's latitude (per-quad derivatives, from the quad's
bottom row on GL's bottom-up frame and its top row on Vulkan's; fixed-point
log2; rho approximations), so the reference is rendered again with every
derivative-based LOD moved by -``lod_band`` and +``lod_band``.  Where that
moves a pixel by more than ``unstable_lsb``, any value between the lowest
and the highest of the three references (per channel) passes within T: a
LOD inside the band gives a value between them (trilinear is linear in the
LOD between levels, point mip picks one of the levels the band reaches).
Measured on llvmpipe / lavapipe (tests/test_mipmaps.py's minified quads:
axis-aligned, rotated 30 and 45 degrees, a perspective tilt, with and without
a LOD bias): 0.05 is needed (gl's perspective quad), 0.125 is used.  The count
is reported (``lod_band_pixels``).

The derivative band (an automatic reference whose pixel stage reaches ``ddx``,
``ddy`` or ``fwidth``): the reference computes them fine, per row and column of
each 2x2 quad, as llvmpipe and lavapipe do (engines/ref/hlsl/interpreter.py);
the specs let a GPU take them coarse, once per quad, so the reference is
rendered again with coarse derivatives from the quads' top-left and from their
bottom-right, and any value between the references passes within T as in the
LOD band (counted with it).  Where control flow splits a quad at a derivative
(undefined on GPUs) those two runs render the pixel 0 and 1: any value passes
there.

The tap band (an automatic reference whose shader reads filtered textures at
one to ``MAX_TAP_SITES`` call sites, validate/run.py): llvmpipe and lavapipe
return a UNORM8 texture's bilinear result at 8 bits, the reference exactly,
and a shader may amplify the difference (an emboss adding 2.5 times two
reads: 5.2 LSB where its plain read is within 1).  The reference is rendered
again per site with that site's reads one 8-bit step higher, and once lower;
a pixel may be off the reference by the sum over the sites of the most either
moved it (within T, counted with the LOD band).  A threshold on a filtered
colour near its edge moves much, and that pixel is then free, as it is
between GPUs.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Tolerance:
    base_lsb: float = 2.0
    texel_gain: float = 2.0
    sub_texel_bits: int = 8
    cap_lsb: float = 4.0
    pass_lsb: float = 1.0
    # Pixels over T outside the edge band that still only WARN (a fraction of
    # the covered pixels); more FAIL.
    warn_fraction: float = 0.0002
    # Any single pixel this far off outside the band fails outright.
    gross_lsb: float = 16.0
    min_iou: float = 0.98
    max_centroid_shift: float = 0.1

    def describe(self) -> str:
        """The rule in one paragraph, for the report."""
        return (
            f"|u8 − 255·ref| ≤ min({self.cap_lsb:g}, {self.base_lsb:g} + local contrast · "
            f"2^−subTexelBits · {self.texel_gain:g}) LSB inside faces; either neighbouring value "
            f"in the edge band; coverage IoU ≥ {self.min_iou}, centroid shift ≤ "
            f"{self.max_centroid_shift} px; renders bit-identical twice; post-processed frames add "
            f"{self.pass_lsb:g} LSB × the chain's gain (bloom: intensity / (1 − threshold)) to T "
            "and the cap; unstable pixels (the automatic reference's float32 run at ±1/256 px "
            f"moves them by more than {self.unstable_lsb:g} LSB) may match either reference; "
            f"mip-mapped textures: any value between the references at LOD ±{self.lod_band:g}"
        )

    # The stability run's shift (pixels; see the module comment).
    stability_shift_px: float = 1.0 / 256.0
    unstable_lsb: float = 0.5
    # The LOD band's half-width in LOD units (module comment).
    lod_band: float = 0.125
