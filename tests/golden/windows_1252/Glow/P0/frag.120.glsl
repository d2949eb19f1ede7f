#version 120

uniform vec4 Globals[6];
varying vec4 v_COLOR0;

void main()
{
    gl_FragData[0] = v_COLOR0 * Globals[0];
}

