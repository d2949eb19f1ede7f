#version 120

uniform vec4 Globals[9];
uniform sampler2D baseSampler;
uniform sampler2D maskSampler;
uniform sampler2D freeSampler;

varying vec2 v_TEXCOORD0;
varying float v_TEXCOORD1;

void main()
{
    gl_FragData[0] = mix(Globals[4], (texture2D(freeSampler, v_TEXCOORD0) * Globals[6] + (texture2D(baseSampler, v_TEXCOORD0) * texture2D(maskSampler, v_TEXCOORD0).w)) + Globals[7], vec4(clamp(v_TEXCOORD1, 0.0, 1.0)));
}

