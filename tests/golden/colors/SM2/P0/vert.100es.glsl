#version 100

uniform vec4 Globals[5];
attribute vec4 a_POSITION0;
attribute vec4 a_COLOR0;
attribute vec4 a_COLOR1;
varying vec4 v_COLOR0;
varying vec4 v_COLOR1;
varying float v_FOG0;

void main()
{
    vec4 _167 = a_POSITION0 * mat4(Globals[0], Globals[1], Globals[2], Globals[3]);
    gl_Position = _167;
    v_COLOR0 = clamp(a_COLOR0 * 2.0, vec4(0.0), vec4(1.0));
    v_COLOR1 = clamp(a_COLOR1 * Globals[4], vec4(0.0), vec4(1.0));
    v_FOG0 = clamp(_167.z * 0.00999999977648258209228515625, 0.0, 1.0);
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

