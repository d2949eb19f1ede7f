#version 450

layout(set = 0, binding = 0, std140) uniform Globals
{
    mat4 worldViewProj;
    layout(row_major) mat4 world;
    mat4 bones[4];
    layout(row_major) mat3 normalMatrix;
    layout(row_major) mat4 viewMatrix;
    vec4 lightDir;
} globals;

layout(location = 0) in vec4 a_POSITION0;
layout(location = 2) in vec3 a_NORMAL0;
layout(location = 1) in vec4 a_BLENDWEIGHT0;
layout(location = 5) in vec4 a_BLENDINDICES0;
layout(location = 0) out vec3 v_TEXCOORD0;
layout(location = 1) out vec4 v_TEXCOORD1;

void main()
{
    vec4 _276 = a_BLENDWEIGHT0;
    vec4 _277 = a_BLENDINDICES0;
    vec3 _285;
    _285 = vec3(0.0);
    for (int _284 = 0; _284 < 4; )
    {
        _285 += ((globals.bones[int(_277[_284])] * a_POSITION0).xyz * _276[_284]);
        _284++;
        continue;
    }
    vec4 _221 = vec4(_285, 1.0);
    gl_Position = globals.worldViewProj * _221;
    v_TEXCOORD0 = globals.normalMatrix * a_NORMAL0;
    v_TEXCOORD1 = globals.viewMatrix * (globals.world * _221);
}

