#version 120

uniform vec4 Globals[11];
attribute vec4 a_POSITION0;
attribute vec3 a_NORMAL0;
attribute vec2 a_TEXCOORD0;
varying vec2 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;

void main()
{
    vec4 _221 = (a_POSITION0 * mat4(Globals[0], Globals[1], Globals[2], Globals[3])) * mat4(Globals[4], Globals[5], Globals[6], Globals[7]);
    mat4 _200 = transpose(mat4(Globals[0], Globals[1], Globals[2], Globals[3]));
    vec2 _179 = Globals[10].xy * (vec2(1.0, 0.9921875) * _221.w) + _221.xy;
    vec4 _260 = _221;
    _260.x = _179.x;
    _260.y = _179.y;
    gl_Position = _260;
    v_TEXCOORD0 = a_TEXCOORD0;
    v_TEXCOORD1 = mat3(_200[0].xyz, _200[1].xyz, _200[2].xyz) * a_NORMAL0;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

