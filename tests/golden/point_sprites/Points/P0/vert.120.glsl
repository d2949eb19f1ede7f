#version 120

uniform vec4 Globals[6];
attribute vec4 a_POSITION0;
attribute vec4 a_COLOR0;
varying vec4 v_COLOR0;

void main()
{
    vec4 _164 = a_POSITION0 * mat4(Globals[0], Globals[1], Globals[2], Globals[3]);
    vec2 _146 = Globals[5].xy * (vec2(1.0, 0.9921875) * _164.w) + _164.xy;
    vec4 _201 = _164;
    _201.x = _146.x;
    _201.y = _146.y;
    gl_Position = _201;
    gl_PointSize = Globals[4].x * a_COLOR0.w;
    v_COLOR0 = clamp(a_COLOR0, vec4(0.0), vec4(1.0));
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

