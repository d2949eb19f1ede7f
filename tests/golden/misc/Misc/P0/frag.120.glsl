#version 120

uniform vec4 Globals[12];
varying vec3 v_TEXCOORD0;
varying vec2 v_TEXCOORD1;
bool useTint;
int bandCount;

void main()
{
    useTint = Globals[4].x != 0.0;
    bandCount = int(Globals[4].y);
    vec4 _283 = vec4(clamp(v_TEXCOORD0.zzz, vec3(0.0), vec3(1.0)), 1.0);
    vec4 _318;
    if (useTint)
    {
        vec3 _225 = _283.xyz * Globals[5].xyz;
        vec4 _299 = _283;
        _299.x = _225.x;
        _299.y = _225.y;
        _299.z = _225.z;
        _318 = _299;
    }
    else
    {
        _318 = _283;
    }
    vec3 _242 = floor(_318.xyz * float(bandCount)) / vec3(float(bandCount));
    vec4 _305 = _318;
    _305.x = _242.x;
    _305.y = _242.y;
    _305.z = _242.z;
    vec3 _256 = _305.xyz * Globals[(bandCount - 1) * 1 + 7].xyz;
    vec4 _311 = _305;
    _311.x = _256.x;
    _311.y = _256.y;
    _311.z = _256.z;
    gl_FragData[0] = _311 * vec4(fract(v_TEXCOORD1), 1.0, 1.0);
}

