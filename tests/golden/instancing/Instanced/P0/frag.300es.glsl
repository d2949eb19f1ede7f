#version 300 es
precision mediump float;
precision highp int;

in highp vec3 v_TEXCOORD3;
in highp vec3 v_TEXCOORD4;
in highp vec3 v_TEXCOORD5;
layout(location = 0) out highp vec4 o_COLOR0;

void main()
{
    o_COLOR0 = vec4(v_TEXCOORD3.y, v_TEXCOORD4.x, v_TEXCOORD5.y, 1.0);
}

