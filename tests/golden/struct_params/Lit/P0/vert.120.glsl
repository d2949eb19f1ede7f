#version 120

struct Light
{
    vec3 Position;
    float Radius;
    vec4 Color;
};

uniform vec4 Globals[12];
attribute vec2 a_TEXCOORD0;
attribute vec4 a_POSITION0;
varying vec2 v_TEXCOORD0;

void main()
{
    vec4 _158 = a_POSITION0 * mat4(Globals[7], Globals[8], Globals[9], Globals[10]);
    vec2 _148 = Globals[11].xy * (vec2(1.0, 0.9921875) * _158.w) + _158.xy;
    vec4 _161 = _158;
    _161.x = _148.x;
    _161.y = _148.y;
    gl_Position = _161;
    v_TEXCOORD0 = a_TEXCOORD0;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

