#version 120

uniform vec4 Globals[12];
attribute vec3 a_POSITION0;
attribute vec3 a_NORMAL0;
varying vec3 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;

void main()
{
    vec4 _187 = vec4(a_POSITION0, 1.0) * mat4(Globals[0], Globals[1], Globals[2], Globals[3]);
    mat4 _189 = transpose(mat4(Globals[0], Globals[1], Globals[2], Globals[3]));
    vec4 _210 = _187 * mat4(Globals[4], Globals[5], Globals[6], Globals[7]);
    vec2 _166 = Globals[11].xy * (vec2(1.0, 0.9921875) * _210.w) + _210.xy;
    vec4 _247 = _210;
    _247.x = _166.x;
    _247.y = _166.y;
    gl_Position = _247;
    v_TEXCOORD0 = mat3(_189[0].xyz, _189[1].xyz, _189[2].xyz) * a_NORMAL0;
    v_TEXCOORD1 = Globals[8].xyz - _187.xyz;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

