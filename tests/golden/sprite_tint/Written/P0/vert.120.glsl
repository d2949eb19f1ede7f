#version 120

uniform vec4 Globals[6];
attribute vec4 a_COLOR0;
attribute vec4 a_POSITION0;
varying vec4 v_COLOR0;

void main()
{
    vec4 _155 = a_POSITION0 * mat4(Globals[1], Globals[2], Globals[3], Globals[4]);
    vec2 _142 = Globals[5].xy * (vec2(1.0, 0.9921875) * _155.w) + _155.xy;
    vec4 _158 = _155;
    _158.x = _142.x;
    _158.y = _142.y;
    gl_Position = _158;
    v_COLOR0 = clamp(a_COLOR0, vec4(0.0), vec4(1.0));
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

