#version 100
precision mediump float;
precision highp int;

void main()
{
    gl_FragData[0] = vec4(0.5, 0.25, 1.0, 1.0);
}

