#version 120

uniform vec4 Globals[33];
attribute vec4 a_POSITION0;
attribute vec3 a_NORMAL0;
attribute vec4 a_BLENDWEIGHT0;
attribute vec4 a_BLENDINDICES0;
varying vec3 v_TEXCOORD0;
varying vec4 v_TEXCOORD1;

void main()
{
    vec4 _312 = a_BLENDWEIGHT0;
    vec4 _313 = a_BLENDINDICES0;
    vec3 _326;
    _326 = vec3(0.0);
    for (int _325 = 0; _325 < 4; )
    {
        _326 += ((mat4(Globals[int(_313[_325]) * 4 + 8], Globals[int(_313[_325]) * 4 + 9], Globals[int(_313[_325]) * 4 + 10], Globals[int(_313[_325]) * 4 + 11]) * a_POSITION0).xyz * _312[_325]);
        _325++;
        continue;
    }
    vec4 _257 = vec4(_326, 1.0);
    vec4 _261 = mat4(Globals[0], Globals[1], Globals[2], Globals[3]) * _257;
    vec2 _213 = Globals[32].xy * (vec2(1.0, 0.9921875) * _261.w) + _261.xy;
    vec4 _322 = _261;
    _322.x = _213.x;
    _322.y = _213.y;
    gl_Position = _322;
    v_TEXCOORD0 = a_NORMAL0 * mat3(Globals[24].xyz, Globals[25].xyz, Globals[26].xyz);
    v_TEXCOORD1 = (_257 * mat4(Globals[4], Globals[5], Globals[6], Globals[7])) * mat4(Globals[27], Globals[28], Globals[29], Globals[30]);
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

