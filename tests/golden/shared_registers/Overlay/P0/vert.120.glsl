#version 120

uniform vec4 Globals[6];
attribute vec2 a_TEXCOORD0;
attribute vec4 a_POSITION0;
varying vec2 v_TEXCOORD0;

void main()
{
    vec4 _151 = a_POSITION0 * mat4(Globals[1], Globals[2], Globals[3], Globals[4]);
    vec2 _141 = Globals[5].xy * (vec2(1.0, 0.9921875) * _151.w) + _151.xy;
    vec4 _154 = _151;
    _154.x = _141.x;
    _154.y = _141.y;
    gl_Position = _154;
    v_TEXCOORD0 = a_TEXCOORD0;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

