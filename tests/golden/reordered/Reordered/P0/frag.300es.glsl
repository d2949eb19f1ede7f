#version 300 es
precision mediump float;
precision highp int;

in highp float v_TEXCOORD3;
in highp vec4 v_COLOR0;
in highp vec3 v_TEXCOORD1;
in highp vec2 v_TEXCOORD0;
layout(location = 0) out highp vec4 o_COLOR0;

void main()
{
    o_COLOR0 = vec4(v_TEXCOORD0, v_TEXCOORD1.z, v_TEXCOORD3) * v_COLOR0;
}

