#version 100
precision mediump float;
precision highp int;

varying highp vec4 v_COLOR0;

void main()
{
    gl_FragData[0] = v_COLOR0;
}

