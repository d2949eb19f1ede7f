#version 120
#ifdef GL_ARB_shading_language_420pack
#extension GL_ARB_shading_language_420pack : require
#endif

uniform vec4 Globals[32];
attribute vec4 a_POSITION0;
attribute vec3 a_NORMAL0;
attribute vec4 a_BLENDWEIGHT0;
attribute vec4 a_BLENDINDICES0;
varying vec3 v_TEXCOORD0;
varying vec4 v_TEXCOORD1;

void main()
{
    vec4 _276 = a_BLENDWEIGHT0;
    vec4 _277 = a_BLENDINDICES0;
    vec3 _285;
    _285 = vec3(0.0);
    for (int _284 = 0; _284 < 4; )
    {
        _285 += ((mat4(Globals[int(_277[_284]) * 4 + 8], Globals[int(_277[_284]) * 4 + 9], Globals[int(_277[_284]) * 4 + 10], Globals[int(_277[_284]) * 4 + 11]) * a_POSITION0).xyz * _276[_284]);
        _284++;
        continue;
    }
    vec4 _221 = vec4(_285, 1.0);
    gl_Position = mat4(Globals[0], Globals[1], Globals[2], Globals[3]) * _221;
    v_TEXCOORD0 = a_NORMAL0 * mat3(Globals[24].xyz, Globals[25].xyz, Globals[26].xyz);
    v_TEXCOORD1 = (_221 * mat4(Globals[4], Globals[5], Globals[6], Globals[7])) * mat4(Globals[27], Globals[28], Globals[29], Globals[30]);
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

