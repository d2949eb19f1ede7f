#version 100
precision mediump float;
precision highp int;

uniform highp vec4 Globals[32];
uniform highp sampler2D sceneSampler;

varying highp vec2 v_TEXCOORD0;

void main()
{
    gl_FragData[0] = clamp((texture2D(sceneSampler, v_TEXCOORD0) - vec4(Globals[0].x)) / vec4(1.0 - Globals[0].x), vec4(0.0), vec4(1.0));
}

