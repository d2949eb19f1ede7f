#version 100
precision mediump float;
precision highp int;

varying highp float v_TEXCOORD3;
varying highp vec4 v_COLOR0;
varying highp vec3 v_TEXCOORD1;
varying highp vec2 v_TEXCOORD0;

void main()
{
    gl_FragData[0] = vec4(v_TEXCOORD0, v_TEXCOORD1.z, v_TEXCOORD3) * v_COLOR0;
}

