#version 300 es
precision mediump float;
precision highp int;

in highp vec4 v_COLOR0;
layout(location = 0) out highp vec4 o_COLOR0;

void main()
{
    o_COLOR0 = v_COLOR0;
}

