#version 100
precision mediump float;
precision highp int;

uniform highp sampler2D baseSampler;

varying highp vec4 v_COLOR0;
varying highp vec2 v_TEXCOORD0;

void main()
{
    highp vec4 _102 = texture2D(baseSampler, v_TEXCOORD0);
    gl_FragData[0] = mix(v_COLOR0, _102, vec4(_102.w));
}

