#version 120

uniform vec4 Globals[6];
varying vec3 v_TEXCOORD0;
varying vec4 v_COLOR0;

void main()
{
    gl_FragData[0] = (v_COLOR0 * Globals[4]) * clamp(v_TEXCOORD0.z, 0.0, 1.0);
}

