#version 120

uniform vec4 Globals[6];
attribute vec4 a_POSITION0;
attribute vec4 a_COLOR0;
attribute vec4 a_COLOR1;
varying vec4 v_COLOR0;
varying vec4 v_COLOR1;
varying float v_FOG0;

void main()
{
    vec4 _201 = a_POSITION0 * mat4(Globals[0], Globals[1], Globals[2], Globals[3]);
    vec2 _177 = Globals[5].xy * (vec2(1.0, 0.9921875) * _201.w) + _201.xy;
    vec4 _266 = _201;
    _266.x = _177.x;
    _266.y = _177.y;
    gl_Position = _266;
    v_COLOR0 = clamp(a_COLOR0 * 2.0, vec4(0.0), vec4(1.0));
    v_COLOR1 = clamp(a_COLOR1 * Globals[4], vec4(0.0), vec4(1.0));
    v_FOG0 = clamp(_201.z * 0.00999999977648258209228515625, 0.0, 1.0);
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

