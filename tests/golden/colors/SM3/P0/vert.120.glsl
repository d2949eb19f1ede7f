#version 120

uniform vec4 Globals[6];
attribute vec4 a_POSITION0;
attribute vec4 a_COLOR0;
varying vec4 v_COLOR0;

void main()
{
    vec4 _168 = a_POSITION0 * mat4(Globals[0], Globals[1], Globals[2], Globals[3]);
    vec2 _154 = Globals[5].xy * (vec2(1.0, 0.9921875) * _168.w) + _168.xy;
    vec4 _231 = _168;
    _231.x = _154.x;
    _231.y = _154.y;
    gl_Position = _231;
    v_COLOR0 = a_COLOR0 * 2.0;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

