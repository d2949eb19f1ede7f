#version 120

uniform vec4 Globals[5];
attribute vec4 a_POSITION0;
attribute vec3 a_NORMAL0;
varying vec3 v_TEXCOORD0;

void main()
{
    vec4 _148 = a_POSITION0 * mat4(Globals[0], Globals[1], Globals[2], Globals[3]);
    mat4 _150 = transpose(mat4(Globals[0], Globals[1], Globals[2], Globals[3]));
    vec2 _138 = Globals[4].xy * (vec2(1.0, 0.9921875) * _148.w) + _148.xy;
    vec4 _160 = _148;
    _160.x = _138.x;
    _160.y = _138.y;
    gl_Position = _160;
    v_TEXCOORD0 = (mat3x4(_150[0], _150[1], _150[2]) * a_NORMAL0).xyz;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

