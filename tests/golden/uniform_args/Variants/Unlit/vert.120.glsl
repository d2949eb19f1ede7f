#version 120

uniform vec4 Globals[6];
attribute vec4 a_POSITION0;
attribute vec3 a_NORMAL0;
varying vec3 v_TEXCOORD0;

void main()
{
    vec4 _168 = (a_POSITION0 + vec4(a_NORMAL0 * 0.0500000007450580596923828125, 0.0)) * mat4(Globals[0], Globals[1], Globals[2], Globals[3]);
    vec2 _148 = Globals[5].xy * (vec2(1.0, 0.9921875) * _168.w) + _168.xy;
    vec4 _195 = _168;
    _195.x = _148.x;
    _195.y = _148.y;
    gl_Position = _195;
    v_TEXCOORD0 = (-a_NORMAL0).xyz;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

