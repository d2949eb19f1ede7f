#version 300 es
precision mediump float;
precision highp int;

uniform highp sampler2D baseSampler;

in highp vec4 v_COLOR0;
in highp vec2 v_TEXCOORD0;
layout(location = 0) out highp vec4 o_COLOR0;

void main()
{
    highp vec4 _102 = texture(baseSampler, v_TEXCOORD0);
    o_COLOR0 = mix(v_COLOR0, _102, vec4(_102.w));
}

