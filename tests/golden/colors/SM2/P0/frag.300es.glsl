#version 300 es
precision mediump float;
precision highp int;

in highp vec4 v_COLOR0;
in highp vec4 v_COLOR1;
in highp float v_FOG0;
layout(location = 0) out highp vec4 o_COLOR0;

void main()
{
    o_COLOR0 = mix(v_COLOR0 + v_COLOR1, vec4(0.5, 0.5, 0.5, 1.0), vec4(v_FOG0));
    gl_FragDepth = v_FOG0;
}

