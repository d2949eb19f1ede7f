#version 100
#extension GL_EXT_frag_depth : require
precision mediump float;
precision highp int;

varying highp vec4 v_COLOR0;
varying highp vec4 v_COLOR1;
varying highp float v_FOG0;

void main()
{
    gl_FragData[0] = mix(v_COLOR0 + v_COLOR1, vec4(0.5, 0.5, 0.5, 1.0), vec4(v_FOG0));
    gl_FragDepthEXT = v_FOG0;
}

